// `graspmap view`'s page (map_view.hpp): one map's object points, best grasps and support plane.
#include "graspmap/map_view.hpp"

#include <fmt/core.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <filesystem>

#include "graspmap/atomic_file.hpp"
#include "graspmap/cloud_io.hpp"
#include "graspmap/error.hpp"
#include "graspmap/file_hash.hpp"
#include "graspmap/html.hpp"
#include "graspmap/map_io.hpp"
#include "report/html_page.hpp"
#include "report/view_data.hpp"

namespace graspmap {

namespace fs = std::filesystem;

std::string map_object_file(const GraspMap& map, const std::string& map_path, const MapViewOptions& options) {
  if (!options.cloud.empty()) return options.cloud;
  if (map.input_file.empty())
    throw Error(map_path + ": the map names no object file; give the object's cloud (--cloud FILE)");
  const fs::path given(map.input_file);
  if (fs::exists(given) || given.is_absolute()) {
    if (!fs::exists(given))
      throw Error(map_path + ": its object file '" + map.input_file +
                  "' does not exist; give the object's cloud (--cloud FILE)");
    return given.string();
  }
  const fs::path beside = fs::path(map_path).parent_path() / given;
  if (fs::exists(beside)) return beside.string();
  throw Error(map_path + ": its object file '" + map.input_file +
              "' is found neither as given nor beside the map; give the object's cloud (--cloud FILE)");
}

std::vector<Eigen::Vector3d> map_object_points(const GraspMap& map, const std::string& map_path,
                                               const MapViewOptions& options) {
  const std::string path = map_object_file(map, map_path, options);
  SamplingParams sampling;
  sampling.point_count = int(std::max<std::size_t>(options.max_points, 1));
  const Cloud cloud = read_object_file(path, sampling);
  if (options.warning && !map.input_hash.empty() && file_fnv1a64(path) != map.input_hash)
    options.warning(path +
                    ": not the file the map was built from (its hash differs from the map's input_hash " +
                    map.input_hash + ")");
  const Eigen::Isometry3d object_from_input(map.input_from_object.inverse());
  std::vector<Eigen::Vector3d> points;
  for (const Eigen::Vector3d& p : report::thinned(cloud.points, options.max_points))
    points.push_back(object_from_input * p);
  return points;
}

std::string map_view_html(const GraspMap& map, const std::vector<Eigen::Vector3d>& object_points,
                          const MapViewOptions& options) {
  if (!viewer_available()) throw Error(kNoViewerMessage);
  const std::string object = fs::path(map.input_file).filename().string();
  const report::json grasps = report::grasps_json(map, options.top);
  report::json scene = {
      {"design", map.gripper_name}, {"object", object}, {"cloud", 0}, {"gripper", 0}, {"grasps", grasps}};
  scene["caption"] = fmt::format("{} on {}: the {} best of {} cells, coloured by grade; object frame (m)",
                                 map.gripper_name, object, grasps.size(), map.cells.size());
  const report::json data = {{"clouds", {report::cloud_json(object_points, map.support)}},
                             {"grippers", {report::gripper_json(report::map_gripper(map, map.input_file))}},
                             {"scenes", {scene}}};
  std::string h = report::page_start("graspmap view: " + map.gripper_name + " on " + object);
  h += "<h1>" + html_escape(map.gripper_name) + " on " + html_escape(object) + "</h1>\n";
  h +=
      "<p>" + std::to_string(map.cells.size()) + " graspable cells; the " + std::to_string(grasps.size()) +
      " best drawn as gripper outlines (palm, pads, links; fingers closed to their contacts). Object file: " +
      html_escape(map.input_file) + ".</p>\n";
  h += report::viewer_section(data);
  return h + report::page_end();
}

MapViewResult write_map_view(const std::string& map_path, const std::string& html_path,
                             const MapViewOptions& options) {
  if (!viewer_available()) throw Error(kNoViewerMessage);
  check_output_path(html_path);
  const GraspMap map = read_map(map_path);
  const std::vector<Eigen::Vector3d> points = map_object_points(map, map_path, options);
  write_file_atomically(html_path, map_view_html(map, points, options));
  return {map_object_file(map, map_path, options), points.size(),
          std::min(map.cells.size(), std::size_t(std::max(options.top, 0)))};
}

}  // namespace graspmap
