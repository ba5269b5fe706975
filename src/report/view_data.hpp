#pragma once
// The data of the 3D view (docs/viewer.md, "Page data"), as JSON for web/src/viewer.js: object
// clouds, gripper outline boxes, and scenes of graded grasps.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graspmap/gripper.hpp"
#include "graspmap/map.hpp"

namespace graspmap::report {

using json = nlohmann::json;

/// Every k-th point (k = ceil(n / max_points)), so at most max_points, in order. Deterministic.
std::vector<Eigen::Vector3d> thinned(const std::vector<Eigen::Vector3d>& points, std::size_t max_points);

/// {"points": [x, y, z, ...] (0.01 mm steps), "plane": [nx, ny, nz, offset] or null, "radius"}:
/// the radius is the largest distance of a point from the origin (the view's scale).
json cloud_json(const std::vector<Eigen::Vector3d>& points, const std::optional<SupportPlane>& plane);

/// The gripper's outline boxes, open: {"name", "boxes": [{"finger": -1 (palm, wrist frame) or
/// f (finger f's local frame: x = closing, so a closed finger is its box moved by its travel
/// along x), "lo": [3], "hi": [3], "wrist_from_local": [12] (rows of [R t])}]}: the palm, then
/// each finger's pad and (when not empty) link.
json gripper_json(const GripperModel& gripper);

/// The `top` best cells (best_cells): [{"p": [3] (m, object frame), "q": [w, x, y, z],
/// "travel": [one per finger, m], "grade"}].
json grasps_json(const GraspMap& map, int top);

/// The map's stored gripper (its YAML); throws graspmap::Error naming `what` if it does not parse.
GripperModel map_gripper(const GraspMap& map, const std::string& what);

}  // namespace graspmap::report
