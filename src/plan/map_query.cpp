// MapQuery: a precomputed map's cells against a scene's table and clutter (include/graspmap/map_query.hpp).
#include "graspmap/map_query.hpp"

#include <chrono>

#include "grasp/scene_collision.hpp"
#include "graspmap/error.hpp"
#include "graspmap/queries.hpp"
#include "gripper/gripper_geometry.hpp"
#include "plan/selection.hpp"

namespace graspmap {

MapQuery::MapQuery(const GraspMap& map, GripperModel gripper, PlanParams params)
    : map_(&map),
      gripper_(std::move(gripper)),
      params_(std::move(params)),
      geometry_(std::make_unique<GripperGeometry>(gripper_)),
      best_first_(best_cells(map, int(map.cells.size()))) {
  check(params_);
  if (!map.gripper_name.empty() && map.gripper_name != gripper_.name)
    throw Error("map: built for the gripper '" + map.gripper_name + "', not '" + gripper_.name + "'");
  if (map.finger_count != 0 && map.finger_count != int(gripper_.fingers.size()))
    throw Error("map: built for a gripper with " + std::to_string(map.finger_count) + " fingers, " +
                gripper_.name + " has " + std::to_string(gripper_.fingers.size()));
  approaches_.reserve(best_first_.size());
  for (const MapCell* c : best_first_) approaches_.push_back(c->rotation.toRotationMatrix().col(2));
  header_ = map;  // the metadata; the cells stay in the map
  header_.cells.clear();
  header_.cells.shrink_to_fit();
}

MapQuery::~MapQuery() = default;
MapQuery::MapQuery(MapQuery&&) noexcept = default;

void MapQuery::query(const Eigen::Isometry3d& world_from_object, const std::optional<SupportPlane>& table,
                     const std::vector<Eigen::Vector3d>& obstacles, PlanResult& result) const {
  const auto t0 = std::chrono::steady_clock::now();
  check_rigid(world_from_object, "world_from_object");
  result.map = header_;
  result.map.input_from_object = world_from_object.matrix();
  result.map.outcomes = OutcomeCounts{};
  if (table) result.table = *table;
  // The scene in the map's object frame, where the cells' poses are.
  const Eigen::Isometry3d object_from_world = world_from_object.inverse(Eigen::Isometry);
  std::optional<SupportPlane> support;
  if (table) support = table->transformed(object_from_world);
  std::vector<Eigen::Vector3d> points;
  points.reserve(obstacles.size());
  for (const Eigen::Vector3d& p : obstacles) points.push_back(object_from_world * p);
  const double spacing = params_.downsample > 0 ? params_.downsample : 0.003;
  // The scene's noise is not estimated here: its points keep the whole collision margin.
  const SceneCollision scene(*geometry_, params_.map.simulation, support, points, spacing,
                             params_.map.simulation.collision_margin);
  const detail::SceneTest test = [&](const MapCell& cell) {
    return scene.grasp(object_from_wrist(cell), cell.finger_travel);
  };
  detail::select_grasps(gripper_, params_, best_first_, approaches_, test, /*stop_at_k=*/true, result);
  // The regions of every cell the scene and the constraints leave; no object model to grade samples.
  if (params_.regions.enabled) {
    const auto t1 = std::chrono::steady_clock::now();
    detail::describe_regions(
        params_, detail::constrained_cells(gripper_, params_, best_first_, approaches_, test, result),
        nullptr, result);
    result.timings["regions"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  }
  result.timings["query"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace graspmap
