#pragma once
// Planning from a precomputed map (docs/planning.md, "A precomputed map"): the object's map built
// offline, placed in a scene by a pose estimate; the online cost is only the query — the scene's
// table and clutter against the map's graspable cells, the approach cone, non-maximum suppression
// and top-k.
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <vector>

#include "graspmap/map.hpp"
#include "graspmap/planner.hpp"
#include "graspmap/support.hpp"

namespace graspmap {

struct GripperGeometry;

/// A map ready for queries: its cells in best-first order (grade, then the smaller push, then the
/// cell id) and the gripper's collision boxes. Constant: query() may run concurrently.
class MapQuery {
 public:
  /// `map` must outlive the query. Uses params' constraints, k, suppression, retreat and
  /// map.simulation (collision margin, approach clearance); checks them (check(PlanParams)).
  /// Throws graspmap::Error when the map was built for another gripper (name or finger count).
  MapQuery(const GraspMap& map, GripperModel gripper, PlanParams params);
  ~MapQuery();
  MapQuery(MapQuery&&) noexcept;

  /// The map's graspable cells placed at world_from_object (the map's object frame in the
  /// world; checked rigid), each kept only if the open gripper, its approach corridor and its
  /// closing pads clear `table` (world frame; none = no table) and the `obstacles` (world-frame
  /// points: the scene's other clusters), under the approach cone and max_width, thinned and cut
  /// at k. Fills result.grasps, counts (the cells after the k-th grasp are not examined:
  /// counts.not_examined), hint, result.map (the map's metadata without its cells, input_from_object
  /// = world_from_object; outcomes count the scene's rejections) and timings["query"]. Reads
  /// result.world_from_camera and result.frame_id; sets result.table to `table` when given. With
  /// params.regions.enabled also result.regions: the regions of every cell the scene and the
  /// constraints leave, their samples not graded (a map holds no object model).
  void query(const Eigen::Isometry3d& world_from_object, const std::optional<SupportPlane>& table,
             const std::vector<Eigen::Vector3d>& obstacles, PlanResult& result) const;

  const GraspMap& map() const { return *map_; }
  const GripperModel& gripper() const { return gripper_; }
  const PlanParams& params() const { return params_; }
  /// The map's cells, best first.
  const std::vector<const MapCell*>& best_first() const { return best_first_; }

 private:
  const GraspMap* map_;
  GripperModel gripper_;
  PlanParams params_;
  std::unique_ptr<GripperGeometry> geometry_;
  std::vector<const MapCell*> best_first_;
  std::vector<Eigen::Vector3d> approaches_;  ///< each best_first_ cell's wrist z, object frame
  GraspMap header_;                          ///< the map without its cells
};

}  // namespace graspmap
