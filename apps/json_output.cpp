#include "json_output.hpp"

#include "graspmap/map_io.hpp"
#include "graspmap/measures.hpp"

namespace graspmap::cli {

using nlohmann::json;

json vector_json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

json frame_json(const Eigen::Vector3d& position, const Eigen::Quaterniond& q) {
  return {{"position", vector_json(position)}, {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

json measures_json(const MeasureValues& values) {
  json measures = json::object();  // NaN (not computed) is written as null
  for (int m = 0; m < kMeasureCount; ++m) measures[std::string(measure_names()[m])] = values[m];
  return measures;
}

namespace {

json counts_json(const MapCounts& c) {
  return {{"cells_in_grid", c.cells_in_grid},
          {"cells_evaluated", c.cells_evaluated},
          {"cells_collision_free", c.cells_collision_free},
          {"cells_graspable", c.cells_graspable}};
}

}  // namespace

std::string observation_name(const GraspMap& map) {
  return map.observation == Observation::Unknown ? std::string("unknown") : to_string(map.observation);
}

json support_json(const GraspMap& map) {
  if (!map.support) return nullptr;
  return {{"normal", vector_json(map.support->normal)}, {"offset", map.support->offset}};
}

json grasp_json(const GraspMap& map, const MapCell& cell) {
  const Eigen::Isometry3d input_pose = cell_pose_in_input(map, cell);
  return {{"cell_id", cell.cell_id},
          {"grade", cell.measures[kGrade]},
          {"object_frame", frame_json(cell.position, cell.rotation)},
          {"input_frame", frame_json(input_pose.translation(), Eigen::Quaterniond(input_pose.linear()))},
          {"measures", measures_json(cell.measures)},
          {"finger_support", cell.finger_support},
          {"finger_travel", cell.finger_travel},
          {"unobserved", cell.unobserved}};  // bit i: finger i closes through unobserved space
}

json grasps_json(const GraspMap& map, const std::vector<const MapCell*>& cells) {
  json list = json::array();
  for (const MapCell* c : cells) list.push_back(grasp_json(map, *c));
  return list;
}

json map_summary_json(const GraspMap& map, const std::string& file, const MapSummary& summary) {
  json best = json::array();
  for (const MapCell& c : summary.top_cells) best.push_back(grasp_json(map, c));
  return {{"file", file},
          {"method", to_string(map.method)},
          {"version", map.version},
          {"gripper", map.gripper_name},
          {"input_file", map.input_file},
          {"input_hash", map.input_hash},
          {"object_points", map.object_points},
          {"grid",
           {{"dims", {map.grid.dims.x(), map.grid.dims.y(), map.grid.dims.z()}},
            {"resolution", map.grid.resolution},
            {"origin", vector_json(map.grid.origin)},
            {"orientation_count", map.grid.orientation_count}}},
          {"counts", counts_json(map.counts)},
          {"grade_histogram", summary.grade_histogram},
          {"timings", map.timings},
          {"observation", observation_name(map)},
          {"viewpoint", map.viewpoint ? vector_json(*map.viewpoint) : json(nullptr)},
          {"support", support_json(map)},
          {"cells_unobserved", summary.cells_unobserved},
          {"quaternion_order", "wxyz"},
          {"best", best}};
}

json error_json(const std::string& kind, const std::string& message, int exit_code) {
  return {{"error", {{"kind", kind}, {"message", message}, {"exit_code", exit_code}}}};
}

}  // namespace graspmap::cli
