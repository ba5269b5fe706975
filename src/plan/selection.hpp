#pragma once
// The planner's choice of grasps from a best-first list of map cells (src/plan/grasp_selection.cpp),
// shared by Planner::select_grasps (a map built for the scene) and MapQuery (a precomputed map).
#include <functional>
#include <optional>
#include <vector>

#include "graspmap/grasp.hpp"
#include "graspmap/planner.hpp"

namespace graspmap::detail {

/// A scene test of a cell (object-frame pose) the map did not make: the table and the clutter
/// around a precomputed map. None = clear.
using SceneTest = std::function<CollisionCause(const MapCell&)>;

/// Each pad face centre at contact (wrist frame): open centre + travel along its closing direction.
std::vector<Eigen::Vector3d> pads_at_contact(const GripperModel& gripper, const MapCell& cell);

/// The largest distance between two of `pads` (the opening width at contact; 0 for one pad).
double opening_width(const std::vector<Eigen::Vector3d>& pads);

/// Whether an approach cone limits anything: a direction given and a cone under half a turn.
bool cone_limits(const std::optional<Eigen::Vector3d>& direction, double cone);

/// True when the unit `approach` lies more than `cone` (rad, cos_cone = cos(cone)) from the unit
/// `direction`; the angle itself is computed only within 1e-12 of the boundary.
bool outside_cone(const Eigen::Vector3d& approach, const Eigen::Vector3d& direction, double cone,
                  double cos_cone);

/// The cells of `best_first` within the approach cone (the cells' approaches: `approaches`, or
/// empty to read them) that `scene` (may be empty) does not reject and no wider than max_width:
/// the cells a plan's regions are made of. result.map.input_from_object is world_from_object.
std::vector<const MapCell*> constrained_cells(const GripperModel& gripper, const PlanParams& params,
                                              const std::vector<const MapCell*>& best_first,
                                              const std::vector<Eigen::Vector3d>& approaches,
                                              const SceneTest& scene, const PlanResult& result);

/// Fills result.regions: the pose regions of `cells` (cells of
/// result.map), the first params.regions.max_regions of them with params.regions.samples samples
/// graded by `evaluator` (none when null), on params.map.threads.
void describe_regions(const PlanParams& params, const std::vector<const MapCell*>& cells,
                      const PoseEvaluator* evaluator, PlanResult& result);

/// Fills result.grasps, counts and hint from `best_first` (the map's cells, best first): cells
/// outside the approach cone are dropped, then those `scene` rejects (counted in
/// result.map.outcomes as collision_support or collision_obstacle), those wider than max_width,
/// then twins and suppressed ones; the first k left are kept. With stop_at_k the cells after the k-th kept
/// one are not examined (counts.not_examined); otherwise they are counted (counts.beyond_k).
/// result.map.input_from_object is world_from_object, result.world_from_camera and result.table set.
/// `approaches`: each best_first cell's approach (wrist z, object frame), or empty (read from the
/// cells; a precomputed list keeps the cone test off the cells' memory).
void select_grasps(const GripperModel& gripper, const PlanParams& params,
                   const std::vector<const MapCell*>& best_first,
                   const std::vector<Eigen::Vector3d>& approaches, const SceneTest& scene, bool stop_at_k,
                   PlanResult& result);

}  // namespace graspmap::detail
