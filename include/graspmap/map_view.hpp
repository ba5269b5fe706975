#pragma once
// The 3D view of a map (graspmap::io; docs/viewer.md): one self-contained HTML page with the
// object's points, the best grasps drawn as gripper outlines (palm, pads and links as line boxes,
// the fingers closed by each cell's travel) coloured by grade, and the support plane. The page
// runs three.js, bundled at build time from web/ and inlined: it works offline.
#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "graspmap/map.hpp"
#include "graspmap/progress.hpp"

namespace graspmap {

/// Whether this build embeds the viewer's script (built with node and web/node_modules). Without
/// it write_map_view throws and design reports leave out their 3D view.
bool viewer_available();

/// The one-line reason write_map_view gives when !viewer_available().
extern const char* const kNoViewerMessage;

struct MapViewOptions {
  int top = 50;                   ///< grasps drawn: the best cells by grade (ties: lower cell id)
  std::size_t max_points = 4000;  ///< object points drawn at most (every k-th point)
  /// The object's cloud or mesh; empty: the map's `input_file` (as given, else beside the map).
  std::string cloud;
  WarningFn warning;  ///< e.g. a cloud whose hash differs from the map's input_hash
};

/// The object's points in the map's object frame: `cloud` (or the map's input_file, looked up as
/// given, then relative to `map_path`'s folder) read as compute reads it (meshes sampled with
/// max_points points), mapped by the inverse of input_from_object, thinned to max_points by a
/// fixed stride. Warns when the file's hash is not the map's input_hash. Throws graspmap::Error
/// naming the file when it is missing or unreadable.
std::vector<Eigen::Vector3d> map_object_points(const GraspMap& map, const std::string& map_path,
                                               const MapViewOptions& options);

/// The page for `map` with these object points (object frame). Throws graspmap::Error
/// kNoViewerMessage when !viewer_available(), and naming the map's gripper when its stored YAML
/// does not parse.
std::string map_view_html(const GraspMap& map, const std::vector<Eigen::Vector3d>& object_points,
                          const MapViewOptions& options = {});

/// What write_map_view drew.
struct MapViewResult {
  std::string cloud;       ///< the object file the points came from
  std::size_t points = 0;  ///< object points drawn
  std::size_t grasps = 0;  ///< grasps drawn
};

/// Reads the map at `map_path`, its object points (map_object_points) and writes the page to
/// `html_path` atomically. Throws graspmap::Error naming the file and the problem.
MapViewResult write_map_view(const std::string& map_path, const std::string& html_path,
                             const MapViewOptions& options = {});

/// The object file map_object_points reads: `options.cloud`, else the map's input_file as given
/// or beside `map_path`. Throws graspmap::Error naming the map and --cloud when there is none.
std::string map_object_file(const GraspMap& map, const std::string& map_path, const MapViewOptions& options);

}  // namespace graspmap
