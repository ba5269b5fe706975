#include "plan_output.hpp"

#include <fmt/core.h>

#include <cmath>

#include "graspmap/measures.hpp"
#include "json_output.hpp"

namespace graspmap::cli {

using nlohmann::json;

namespace {

json pose_json(const Eigen::Isometry3d& pose, const std::string& frame_id) {
  json j = frame_json(pose.translation(), Eigen::Quaterniond(pose.linear()));
  j["frame_id"] = frame_id;
  return j;
}

json planned_grasp_json(const PlanResult& r, const PlannedGrasp& g, int rank) {
  return {{"rank", rank},
          {"cell_id", g.cell.cell_id},
          {"score", g.score},
          {"frame_id", r.frame_id},
          {"wrist_pose", pose_json(g.world_from_wrist, r.frame_id)},
          {"wrist_pose_object", pose_json(g.object_from_wrist, "object")},
          {"wrist_pose_camera", pose_json(g.camera_from_wrist, "camera")},
          {"tcp", vector_json(g.tcp)},
          {"opening_width", g.opening_width},
          {"approach", vector_json(g.approach)},
          {"closing", vector_json(g.closing)},
          {"pre_grasp_pose", pose_json(g.world_from_pregrasp, r.frame_id)},
          {"retreat_pose", pose_json(g.world_from_retreat, r.frame_id)},
          {"measures", measures_json(g.cell.measures)},
          {"finger_support", g.cell.finger_support},
          {"finger_travel", g.cell.finger_travel},
          {"unobserved", g.cell.unobserved}};
}

json rejected_json(const PlanResult& r) {
  const OutcomeCounts& o = r.map.outcomes;
  const PlanCounts& c = r.counts;
  return {{"collision_table", o.collision_support},
          {"collision_object", o.collision_object},
          {"collision_other_clusters", o.collision_obstacle},
          {"too_few_contacts", o.too_few_contacts},
          {"support", o.rejected_support},
          {"friction_cone", o.rejected_friction_cone},
          {"centroid_distance", o.rejected_centroid_distance},
          {"push", o.rejected_push},
          {"friction_load", o.rejected_friction_load},
          {"approach_cone", c.outside_cone},
          {"max_width", c.too_wide},
          {"finger_swapped_twins", c.twins},
          {"suppressed", c.suppressed},
          {"beyond_k", c.beyond_k},
          {"not_examined", c.not_examined},
          {"unobserved", c.unobserved}};
}

json scene_json(const PlanResult& r, const std::string& input, const std::string& gripper) {
  json clusters = json::array();
  for (const SceneCluster& c : r.clusters)
    clusters.push_back({{"id", c.id},
                        {"points", c.points},
                        {"centroid", vector_json(c.centroid)},
                        {"extent", vector_json(c.extent)},
                        {"height", c.height},
                        {"camera_distance", c.camera_distance},
                        {"on_table", c.on_table}});
  return {{"input", input},
          {"gripper", gripper},
          {"frame_id", r.frame_id},
          {"quaternion_order", "wxyz"},
          {"world_from_camera", pose_json(r.world_from_camera, r.frame_id)},
          {"scene_points", r.scene_points},
          {"table",
           {{"normal", vector_json(r.table.normal)}, {"offset", r.table.offset}, {"points", r.table_points}}},
          {"clusters", clusters}};
}

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// The plan's pose regions: the $defs/regions of the schema. Positions and bounds of the map's
// object frame; the central pose also in the world.
json regions_json(const PlanResult& r) {
  const PlanRegions& set = *r.regions;
  const GridSpec& grid = r.map.grid;
  const Eigen::Isometry3d world_from_object(r.map.input_from_object);
  json items = json::array();
  for (const PoseRegion& g : set.regions) {
    Eigen::Isometry3d centre = Eigen::Isometry3d::Identity();
    centre.linear() = g.central_rotation.toRotationMatrix();
    centre.translation() = g.position_bounds.center();
    items.push_back({{"id", g.id},
                     {"cells", g.cell_ids.size()},
                     {"best_grade", g.best_grade},
                     {"mean_grade", g.mean_grade},
                     {"best_cell_id", g.best_cell_id},
                     {"position_min_object", vector_json(g.position_bounds.min())},
                     {"position_max_object", vector_json(g.position_bounds.max())},
                     {"central_pose", pose_json(world_from_object * centre, r.frame_id)},
                     {"central_pose_object", pose_json(centre, "object")},
                     {"max_angle", g.max_angle},
                     {"samples", g.samples},
                     {"samples_accepted", g.samples_accepted},
                     {"accepted_fraction", number_or_null(g.accepted_fraction())},
                     {"sample_mean_grade", number_or_null(g.sample_mean_grade)}});
  }
  return {{"connectivity", set.params.connectivity},
          {"orientation_neighbour_angle", orientation_neighbour_angle(grid.orientation_count)},
          {"position_extent", 0.5 * grid.resolution},
          {"orientation_extent", 0.5 * orientation_spacing(grid.orientation_count)},
          {"samples_per_region", set.graded ? set.params.samples : 0},
          {"min_grade", set.params.min_grade},
          {"seed", set.params.seed},
          {"graded", set.graded},
          {"found", set.found},
          {"cells", set.cells},
          {"world_from_object", pose_json(world_from_object, r.frame_id)},
          {"regions", items}};
}

// One object cluster's plan: the $defs/cluster_plan of the schema.
json cluster_plan_json(const PlanResult& r) {
  json grasps = json::array();
  for (std::size_t i = 0; i < r.grasps.size(); ++i)
    grasps.push_back(planned_grasp_json(r, r.grasps[i], int(i) + 1));
  json j = {{"chosen_cluster", r.chosen},
            {"chosen_by", r.chosen_by},
            {"obstacle_points", r.obstacle_points},
            {"map",
             {{"cells_evaluated", r.map.counts.cells_evaluated},
              {"cells_collision_free", r.map.counts.cells_collision_free},
              {"cells_graspable", r.map.counts.cells_graspable}}},
            {"rejected", rejected_json(r)},
            {"grasps", grasps},
            {"hint", r.hint.empty() ? json(nullptr) : json(r.hint)},
            {"timings", r.timings}};
  if (r.regions) j["regions"] = regions_json(r);
  return j;
}

}  // namespace

json plan_json(const PlanResult& r, const std::string& input, const std::string& gripper) {
  json j = scene_json(r, input, gripper);
  j.update(cluster_plan_json(r));
  return j;
}

json plan_all_json(const std::vector<PlanResult>& results, const PlanResult& scene, const std::string& input,
                   const std::string& gripper, double total_seconds) {
  json j = scene_json(scene, input, gripper);
  json plans = json::array();
  for (const PlanResult& r : results) plans.push_back(cluster_plan_json(r));
  j["plans"] = plans;
  j["timings"] = {
      {"segmentation", scene.timings.count("segmentation") ? scene.timings.at("segmentation") : 0.0},
      {"total", total_seconds}};
  return j;
}

void print_clusters(const PlanResult& r) {
  fmt::print("table: n = [{:+.4f} {:+.4f} {:+.4f}], offset {:+.4f} m ({} points; {} frame)\n",
             r.table.normal.x(), r.table.normal.y(), r.table.normal.z(), r.table.offset, r.table_points,
             r.frame_id);
  fmt::print("clusters ({} frame):\n", r.frame_id);
  for (const SceneCluster& c : r.clusters)
    fmt::print(
        "  {} {:>2}: {:>6} points, centroid [{:+.3f} {:+.3f} {:+.3f}] m, extent [{:.3f} {:.3f} {:.3f}] m, "
        "{:.3f} m from the camera, {}\n",
        c.id == r.chosen ? '*' : ' ', c.id, c.points, c.centroid.x(), c.centroid.y(), c.centroid.z(),
        c.extent.x(), c.extent.y(), c.extent.z(), c.camera_distance,
        c.on_table ? "on the table" : "off the table");
  if (r.chosen >= 0) fmt::print("object: cluster {} ({})\n", r.chosen, r.chosen_by);
}

void print_plan_text(const PlanResult& r) {
  const bool precomputed = r.timings.count("query") > 0;  // MapQuery: the map came from a file
  fmt::print("{}: {} cells evaluated, {} collision-free, {} graspable; {} obstacle points; {:.2f} s in all\n",
             precomputed ? "precomputed map" : "map", r.map.counts.cells_evaluated,
             r.map.counts.cells_collision_free, r.map.counts.cells_graspable, r.obstacle_points,
             r.timings.count("total") ? r.timings.at("total") : 0.0);
  const OutcomeCounts& o = r.map.outcomes;
  const PlanCounts& c = r.counts;
  fmt::print(
      "rejected: {} hit the table, {} the object, {} other clusters; {} too few contacts; {} by the "
      "acceptance "
      "tests; {} outside the approach cone, {} too wide; {} finger-swapped twins, {} near a better grasp\n",
      o.collision_support, o.collision_object, o.collision_obstacle, o.too_few_contacts,
      o.rejected_support + o.rejected_friction_cone + o.rejected_centroid_distance + o.rejected_push +
          o.rejected_friction_load,
      c.outside_cone, c.too_wide, c.twins, c.suppressed);
  if (c.unobserved > 0) fmt::print("{} grasps reach into space the camera did not see\n", c.unobserved);
  if (c.not_examined > 0) fmt::print("{} cells after the k-th grasp not examined\n", c.not_examined);
  if (r.grasps.empty())
    fmt::print("no grasp: {}\n", r.hint);
  else
    print_grasps(r);
  if (r.regions) print_regions(r);
}

void print_regions(const PlanResult& r) {
  const PlanRegions& set = *r.regions;
  fmt::print("{} pose regions ({}-connected voxels, neighbouring orientations) of {} cells{}:\n", set.found,
             set.params.connectivity, set.cells,
             set.regions.size() < set.found ? fmt::format(", the {} largest", set.regions.size()) : "");
  for (const PoseRegion& g : set.regions) {
    const Eigen::Vector3d lo = g.position_bounds.min(), hi = g.position_bounds.max();
    fmt::print(
        "  region {:>2}: {:>5} cells, grade best {:.4f} mean {:.4f}, object frame x [{:+.3f} {:+.3f}] y "
        "[{:+.3f} "
        "{:+.3f}] z [{:+.3f} {:+.3f}] m, orientations within {:.1f} deg of the mean",
        g.id, g.cell_ids.size(), g.best_grade, g.mean_grade, lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z(),
        g.max_angle * 180 / 3.14159265358979323846);
    if (g.samples > 0) fmt::print(", {} of {} samples accepted", g.samples_accepted, g.samples);
    fmt::print("\n");
  }
}

void print_grasps(const PlanResult& r) {
  fmt::print("{} grasps ({} frame; quaternions as w, x, y, z):\n", r.grasps.size(), r.frame_id);
  for (std::size_t i = 0; i < r.grasps.size(); ++i) {
    const PlannedGrasp& g = r.grasps[i];
    const Eigen::Vector3d t = g.world_from_wrist.translation();
    const Eigen::Quaterniond q(g.world_from_wrist.linear());
    fmt::print(
        "#{:<3} score {:.4f}  wrist [{:+.4f} {:+.4f} {:+.4f}] m  q_wxyz [{:+.4f} {:+.4f} {:+.4f} {:+.4f}]  "
        "tcp [{:+.4f} {:+.4f} {:+.4f}]  width {:.4f} m  approach [{:+.3f} {:+.3f} {:+.3f}]{}\n",
        i + 1, g.score, t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z(), g.tcp.x(), g.tcp.y(), g.tcp.z(),
        g.opening_width, g.approach.x(), g.approach.y(), g.approach.z(),
        g.cell.unobserved ? "  UNOBSERVED" : "");
  }
}

}  // namespace graspmap::cli
