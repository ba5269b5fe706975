#pragma once
// Step 4: contact simulation of one wrist pose. The open gripper is placed; the pose is
// infeasible when the palm or an open finger holds cloud points or meets the object's support,
// or when the way in (the approach corridor) does; each finger then closes along
// its path until its pad meets the cloud, and its contact patch is the set of points within the
// pad's compliance depth of that first contact (docs/simulation.md).
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "graspmap/gripper.hpp"
#include "graspmap/object_model.hpp"
#include "graspmap/parameters.hpp"

namespace graspmap {

struct SimulationParams {
  /// The open gripper's palm and finger boxes, grown by this on every side, must hold no cloud
  /// point and clear the support by it (m). A negative margin tolerates points up to that deep
  /// inside them. Against the points of a measured cloud the margin is lowered by
  /// noise_band x ObjectModel::sensor_noise (GraspSimulator::point_margin): its points scatter
  /// about that far in front of the surface, so the margin is kept from the surface, not from its
  /// noisiest points.
  double collision_margin = 0.002;
  double compliance =
      0.002;  ///< pad compliance depth: the patch is the points within this of first contact (m)
  /// The patch band is compliance + noise_band x the object's surface noise (ObjectModel::noise):
  /// on a noisy scan the first point a pad meets lies in front of the surface by up to about
  /// twice the noise, and the band must still reach the surface's points behind it. The same
  /// band lowers the collision margin against a measured cloud's points (collision_margin).
  double noise_band = 3.0;
  /// The approach corridor: the open gripper swept back along -approach (wrist -z) by this much
  /// must be free of cloud points and clear the support by collision_margin (m; 0 = no corridor).
  double approach_clearance = 0.05;
};

/// The field table of SimulationParams (parameters.hpp), in declaration order.
const std::vector<ParamField<SimulationParams>>& simulation_param_fields();

/// One finger's outcome.
struct FingerContact {
  bool touching = false;
  double travel = 0;       ///< travel used until first contact (m); full travel if none
  std::vector<int> patch;  ///< indices of the object's points in the contact patch
};

enum class GraspStatus { Collision, TooFewContacts, Grasp };

/// What a pose of status Collision collides with, in the order the tests run.
enum class CollisionCause {
  None,      ///< no collision
  Support,   ///< the open gripper, its approach corridor or a closing pad meets the support plane
  Object,    ///< the open gripper or its approach corridor holds object points
  Obstacle,  ///< ... holds obstacle points (ObjectModel::obstacles), or a closing pad meets them
};

struct GraspResult {
  GraspStatus status = GraspStatus::Collision;
  CollisionCause collision = CollisionCause::None;  ///< set when status is Collision
  std::vector<FingerContact> fingers;
  /// Symmetric jaws: how far the object is pushed while both pads centre on it (m).
  double centring_shift = 0;
  int touching_fingers() const;
};

/// What the simulations that used a workspace read (for benchmarks): point-grid box queries,
/// and the points those queries read (the runs of grid cells they visited).
struct QueryCounts {
  std::int64_t queries = 0;
  std::int64_t points = 0;
};

/// Per-thread scratch memory, so repeated simulations do not allocate (Model/Data split).
struct SimulationWorkspace {
  std::vector<double> depth;  ///< closing-axis depth of each swept point found
  QueryCounts counts;         ///< accumulated over every simulation with this workspace
};

struct GripperGeometry;  // boxes derived from the gripper model (src/gripper/gripper_geometry.hpp)
class PointGrid;         // the object's points binned for box queries (src/geometry/point_grid.hpp)
class SceneCollision;    // the support and the obstacle points (src/grasp/scene_collision.hpp)

/// The constant part of the simulation: object, gripper and the boxes derived from it.
/// The object and gripper must outlive the simulator.
class GraspSimulator {
 public:
  GraspSimulator(const ObjectModel& object, const GripperModel& gripper, const SimulationParams& params = {});
  ~GraspSimulator();

  /// Simulates the grasp with the wrist at `object_from_wrist` (object frame). Status Collision:
  /// the open gripper or its approach corridor holds cloud or obstacle points or comes within the
  /// collision margin of the object's support, or a closing pad would (result.collision says
  /// which). Obstacle points block but never give contacts. Deterministic; safe to call
  /// concurrently with distinct workspaces.
  void simulate(const Eigen::Isometry3d& object_from_wrist, SimulationWorkspace& workspace,
                GraspResult& result) const;

  /// True when the open gripper and its approach corridor are free of cloud and obstacle points
  /// and clear the support (the first test of simulate).
  bool open_gripper_fits(const Eigen::Isometry3d& object_from_wrist) const;
  /// What the open gripper or its approach corridor collides with first (support, object points,
  /// obstacle points), or None.
  CollisionCause open_gripper_collision(const Eigen::Isometry3d& object_from_wrist) const;
  /// The same, adding the point queries it makes to `counts`.
  CollisionCause open_gripper_collision(const Eigen::Isometry3d& object_from_wrist,
                                        QueryCounts& counts) const;
  /// True when the open gripper or its approach corridor comes within the collision margin of the
  /// object's support (the first test of simulate; false without a support): a few dot products.
  bool open_gripper_meets_support(const Eigen::Isometry3d& object_from_wrist) const;
  /// Depth of the contact patch behind the first contact: compliance + noise_band x noise (m).
  double contact_band() const { return contact_band_; }
  /// The margin the open gripper keeps from cloud and obstacle points: collision_margin less
  /// noise_band x the object's sensor noise (m; the support keeps collision_margin).
  double point_margin() const { return point_margin_; }
  /// No cloud point farther than this from the wrist origin can influence a grasp (m).
  double reach() const { return reach_; }
  const ObjectModel& object() const { return object_; }
  const GripperModel& gripper() const { return gripper_; }
  const SimulationParams& params() const { return params_; }
  const GripperGeometry& geometry() const { return *geometry_; }

 private:
  const ObjectModel& object_;
  const GripperModel& gripper_;
  SimulationParams params_;
  std::unique_ptr<GripperGeometry> geometry_;
  double reach_ = 0;
  double contact_band_ = 0;
  double point_margin_ = 0;
  std::unique_ptr<PointGrid> points_;
  std::unique_ptr<SceneCollision> scene_;  ///< the object's support and obstacle points
};

}  // namespace graspmap
