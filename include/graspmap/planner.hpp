#pragma once
// Online grasp planning (docs/planning.md): a depth capture of a table scene, placed in the world
// by world_from_camera -> the table plane and the clusters on it -> one object's map (the table its
// support, every other cluster an obstacle) -> ranked, constrained, diverse grasps in the world
// frame, with the poses a motion planner needs (pre-grasp, grasp, retreat).
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "graspmap/cloud.hpp"
#include "graspmap/gripper.hpp"
#include "graspmap/map.hpp"
#include "graspmap/map_builder.hpp"
#include "graspmap/parameters.hpp"
#include "graspmap/pose_evaluator.hpp"
#include "graspmap/pose_regions.hpp"
#include "graspmap/preprocess.hpp"
#include "graspmap/progress.hpp"
#include "graspmap/support.hpp"
#include "graspmap/unobserved_space.hpp"

namespace graspmap {

namespace detail {
struct Scene;  // a segmented scene (src/plan/planner.cpp)
}

struct PlanParams {
  /// The object's and the obstacles' points are voxel-downsampled to this spacing after
  /// segmentation, which sees every point (m; 0 = every point).
  double downsample = 0.003;
  /// Table plane (RANSAC) and clusters (Euclidean); its `pick` is not used (PlanParams::pick is).
  SegmentParams segmentation;
  /// Fewer points on the dominant plane than this: there is no table.
  int min_table_points = 200;
  /// A cluster stands on the table when its lowest point lies at most this far above the plane and
  /// a table point lies within this distance of one of its points (m).
  double table_gap = 0.02;
  /// The object: the cluster with the point nearest this point (world frame)...
  std::optional<Eigen::Vector3d> pick;
  /// ... or the cluster with this id (PlanResult::clusters); neither: the cluster on the table
  /// whose nearest point is nearest the camera.
  std::optional<int> cluster;
  /// Sensor position, camera frame, for the normals and the unobserved flags: default the cloud's
  /// viewpoint, else the camera origin.
  std::optional<Eigen::Vector3d> viewpoint;
  bool recompute_normals = false;  ///< estimate normals even where the cloud has them
  NormalParams normals;            ///< its viewpoint is not used (the one above is)
  /// The map of the object: grid, simulation (approach_clearance is the pre-grasp distance),
  /// measures, acceptance.
  MapParams map;
  /// Grasps approach along this direction (world frame, the way the gripper moves: 0,0,-1 is
  /// top-down) within approach_cone; none = any direction.
  std::optional<Eigen::Vector3d> approach_direction;
  double approach_cone = 3.14159265358979323846;  ///< rad; pi = off
  /// Grasps whose opening width (the distance between the pads at contact) exceeds this are
  /// dropped (m; inf = off).
  double max_width = std::numeric_limits<double>::infinity();
  int k = 10;  ///< grasps returned at most
  /// Non-maximum suppression: a grasp whose TCP lies within min_distance of a better kept one and
  /// whose orientation lies within min_angle of it is dropped (for a symmetric two-finger gripper
  /// the finger-swapped orientation counts as the same).
  double min_distance = 0.01;
  double min_angle = 20 * 3.14159265358979323846 / 180;
  double retreat_distance =
      0.1;  ///< the retreat pose lies this far above the grasp, along the table normal (m)
  std::string frame_id = "world";  ///< the world frame's name, copied to the result
  /// Pose regions (PlanResult::regions) of the cells left after the constraints (off by default).
  RegionParams regions;
  /// The space the camera did not see (behind observed surfaces, pixels without depth, outside the
  /// view) is an obstacle: for the palm and its approach corridor everywhere, for the fingers
  /// beyond unobserved_margin of the object's box (UnobservedSpace, docs/planning.md). Off by
  /// default: a map's grasps are then those of the seen geometry alone.
  bool avoid_unobserved = false;
  /// A point up to this far behind an observed surface is on it, i.e. observed (m).
  double unobserved_tolerance = 0.01;
  /// The fingers may enter unobserved space within this distance of the object cluster's bounding
  /// box (world axes), where it is most likely the object's own occluded back (m).
  double unobserved_margin = 0.04;
};

/// The field table of PlanParams's numeric fields (parameters.hpp), in declaration order.
const std::vector<ParamField<PlanParams>>& plan_param_fields();

/// Throws graspmap::Error "PlanParams::<field>: ..." (or the nested struct's) for a field out of
/// range, a non-finite pick or viewpoint, a zero or non-finite approach direction, a negative
/// cluster id, or regions outside check(RegionParams).
void check(const PlanParams& params);

/// One cluster of the scene (world frame).
struct SceneCluster {
  int id = 0;  ///< index in PlanResult::clusters
  std::size_t points = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();  ///< side lengths of its world-axis bounding box (m)
  double height = 0;                                 ///< its lowest point's height above the table plane (m)
  double camera_distance = 0;                        ///< its nearest point's distance from the camera (m)
  bool on_table = false;                             ///< stands on the table (PlanParams::table_gap)
};

/// One planned grasp. Poses are frame_from_wrist (docs/conventions.md): wrist origin at the palm
/// centre, z = approach, x = finger 1's closing direction.
struct PlannedGrasp {
  MapCell cell;      ///< the map cell: object-frame pose, measures, supports, travels
  double score = 0;  ///< the cell's grade
  Eigen::Isometry3d world_from_wrist = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d object_from_wrist = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d camera_from_wrist = Eigen::Isometry3d::Identity();
  Eigen::Vector3d tcp = Eigen::Vector3d::Zero();  ///< world: the mean of the pad face centres at contact
  double opening_width = 0;  ///< largest distance between two pad face centres at contact (m)
  Eigen::Vector3d approach = Eigen::Vector3d::UnitZ();  ///< world, unit: wrist z
  Eigen::Vector3d closing = Eigen::Vector3d::UnitX();   ///< world, unit: wrist x (finger 1 closes along it)
  /// The wrist approach_clearance behind the grasp along -approach (the approach corridor's start).
  Eigen::Isometry3d world_from_pregrasp = Eigen::Isometry3d::Identity();
  /// The wrist retreat_distance above the grasp along the table normal.
  Eigen::Isometry3d world_from_retreat = Eigen::Isometry3d::Identity();
};

/// What the planner dropped after the map (the map's own reasons: GraspMap::outcomes).
struct PlanCounts {
  std::int64_t map_grasps = 0;    ///< the map's graspable cells
  std::int64_t outside_cone = 0;  ///< approach outside the approach cone
  std::int64_t too_wide = 0;      ///< opening width over max_width
  std::int64_t twins = 0;         ///< finger-swapped twins of a kept grasp
  std::int64_t suppressed = 0;    ///< near a better kept grasp (min_distance and min_angle)
  std::int64_t beyond_k = 0;      ///< distinct grasps after the k kept
  /// Cells of a precomputed map the scene rejected (MapQuery; also counted in the map's outcomes
  /// as collision_support and collision_obstacle).
  std::int64_t scene_collisions = 0;
  /// Cells not looked at because k grasps were found (MapQuery stops there; Planner::plan does not).
  std::int64_t not_examined = 0;
  /// Distinct grasps within k (after suppression) that reach into space the camera did not see
  /// (PlanParams::avoid_unobserved); the next cell is tried in their place.
  std::int64_t unobserved = 0;
};

/// A plan's pose regions: the connected sets of the map's cells that meet the constraints (approach
/// cone, max_width; with a precomputed map, also the scene), largest first.
struct PlanRegions {
  RegionParams params;              ///< as used
  std::vector<PoseRegion> regions;  ///< the first params.max_regions (all when 0)
  std::size_t found = 0;            ///< regions in all
  std::size_t cells = 0;            ///< their cells in all
  /// Their samples were graded by the pose evaluator (not with a precomputed map: no object model).
  bool graded = false;
};

struct PlanResult {
  std::string frame_id;
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  std::size_t scene_points = 0;  ///< points of the scene (finite ones)
  SupportPlane table;            ///< world frame, normal toward the camera
  std::size_t table_points = 0;
  std::vector<SceneCluster> clusters;
  int chosen = -1;                   ///< the object's cluster id
  std::string chosen_by;             ///< "nearest the camera", "pick" or "cluster id"
  std::size_t obstacle_points = 0;   ///< points of the other clusters near enough to matter
  GraspMap map;                      ///< the object's map; its input frame is the world frame
  std::vector<PlannedGrasp> grasps;  ///< best first
  PlanCounts counts;
  /// When there is no grasp: one line on why, naming the parameters that may help ("" otherwise).
  std::string hint;
  std::map<std::string, double> timings;  ///< seconds: segmentation, object, map, selection, total
  /// With PlanParams::regions.enabled: the pose regions of the cells left after the constraints.
  std::optional<PlanRegions> regions;
  /// The object's model the map was built from (table as support, other clusters as obstacles;
  /// null for a precomputed map): what Planner::pose_evaluator grades poses against.
  std::shared_ptr<const ObjectModel> object;
  /// With PlanParams::avoid_unobserved: the scene's unobserved space the grasps were tested against.
  std::shared_ptr<const UnobservedSpace> unobserved_space;
};

/// The planner: constant, so plan() may run concurrently on different scenes.
class Planner {
 public:
  /// Checks the parameters (check(PlanParams)) and copies them and the gripper.
  Planner(GripperModel gripper, PlanParams params = {});

  /// The table and the clusters of `scene` (camera frame), in the world frame; PlanResult holds
  /// only the scene fields (up to chosen and chosen_by). Throws graspmap::Error when there is no
  /// table plane, no cluster, no cluster on the table (for the default choice), an unknown cluster
  /// id, or when world_from_camera is not a rigid transform.
  PlanResult segment(const Cloud& scene, const Eigen::Isometry3d& world_from_camera) const;

  /// segment(), then the object's model and map (the table its support, every other cluster an
  /// obstacle) and the grasps. `progress` reports the normal estimation and the map, and cancels
  /// them (graspmap::Cancelled). Bit-identical for any MapParams::threads.
  PlanResult plan(const Cloud& scene, const Eigen::Isometry3d& world_from_camera,
                  const ProgressFn& progress = {}, const WarningFn& warning = {}) const;

  /// segment() once, then plan() for every cluster on the table, in cluster id order: each result
  /// holds the scene and one cluster's map and grasps (chosen = its id, chosen_by "every cluster on
  /// the table"; timings' total = the segmentation plus its own stages). A cluster that cannot be
  /// planned (too few points for a model, a shape the model refuses) gets no grasps and the
  /// error's message as its hint; the others go on. Throws as segment() does.
  std::vector<PlanResult> plan_all(const Cloud& scene, const Eigen::Isometry3d& world_from_camera,
                                   const ProgressFn& progress = {}, const WarningFn& warning = {}) const;

  /// Plans with a precomputed map of the object (its gripper must be this planner's) placed by a
  /// pose estimate: world_from_model is the pose of the map's input frame (the model file's
  /// frame, as a pose estimator reports it) in the world, so the map's object frame lies at
  /// world_from_model * map.input_from_object. segment() as plan() (the object: the cluster
  /// nearest the placed map's origin unless PlanParams::cluster or pick say otherwise; chosen_by
  /// "object pose"), then only the query (MapQuery, include/graspmap/map_query.hpp) against the
  /// table and the other clusters. Throws graspmap::Error as segment() does, and when
  /// world_from_model is not rigid.
  PlanResult plan_with_map(const Cloud& scene, const Eigen::Isometry3d& world_from_camera,
                           const GraspMap& map, const Eigen::Isometry3d& world_from_model) const;

  /// The grasps of `result.map` (already built) under the constraints, ranked and thinned; fills
  /// result.grasps, counts and hint.
  void select_grasps(PlanResult& result) const;

  /// Grades any wrist pose against `result`'s object, table and other clusters as its map's cells
  /// were graded, under this planner's approach cone and max_width (PoseEvaluator; world frame =
  /// result's). Throws graspmap::Error when the result has no object model (a precomputed map).
  std::shared_ptr<const PoseEvaluator> pose_evaluator(const PlanResult& result) const;

  /// The pose regions of result.map's cells under the constraints (PlanParams::regions), their
  /// samples graded when the result has an object model; fills result.regions and
  /// timings["regions"]. plan() calls it when regions.enabled (result.map must hold its cells:
  /// a precomputed map's query finds its regions itself, MapQuery::query).
  void find_regions(PlanResult& result) const;

  const PlanParams& params() const { return params_; }
  const GripperModel& gripper() const { return gripper_; }
  /// How far from the object other clusters' points can matter: the gripper's reach, the
  /// approach corridor and the collision margin (m).
  double reach() const;

 private:
  void plan_object(const detail::Scene& scene, PlanResult& result, const ProgressFn& progress,
                   const WarningFn& warning) const;

  GripperModel gripper_;
  PlanParams params_;
};

/// Throws graspmap::Error "<what>: ..." unless `pose` is finite and rigid (orthonormal rotation
/// with determinant +1 to 1e-6, last row 0 0 0 1).
void check_rigid(const Eigen::Isometry3d& pose, const std::string& what);

}  // namespace graspmap
