#pragma once
// The CLI's JSON shapes, one per concept, each described by a JSON Schema in docs/schemas/: a
// grasp (grasp.schema.json), a map summary (map-summary.schema.json, from compute and info), and
// an error (error.schema.json, on stderr in --json mode). Quaternions are (w, x, y, z) in every
// shape, as the key names say.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "graspmap/map.hpp"
#include "graspmap/queries.hpp"

namespace graspmap::cli {

/// [x, y, z].
nlohmann::json vector_json(const Eigen::Vector3d& v);

/// {"position": [x, y, z], "quaternion_wxyz": [w, x, y, z]}.
nlohmann::json frame_json(const Eigen::Vector3d& position, const Eigen::Quaterniond& q);

/// {measure name: value}, null where not computed (NaN).
nlohmann::json measures_json(const MeasureValues& values);

/// One graspable cell: id, grade, wrist pose in the object and input frames, every measure (null:
/// not computed), per-finger support and travel, and the unobserved bits.
nlohmann::json grasp_json(const GraspMap& map, const MapCell& cell);

/// A list of cells as grasp_json objects, in the given order.
nlohmann::json grasps_json(const GraspMap& map, const std::vector<const MapCell*>& cells);

/// What a map holds, for `compute` (file = the map written) and `info` (file = the map read):
/// provenance, grid, counts, histogram, timings, observation, support and `summary.top_cells` as
/// grasps under "best".
nlohmann::json map_summary_json(const GraspMap& map, const std::string& file, const MapSummary& summary);

/// The --json error object: {"error": {"kind", "message", "exit_code"}}; kind is "usage" (exit 2)
/// or "error" (exit 1).
nlohmann::json error_json(const std::string& kind, const std::string& message, int exit_code);

/// Where the support plane is, or null.
nlohmann::json support_json(const GraspMap& map);

/// "single_view", "complete", "not_computed", or "unknown" for maps older than the flags.
std::string observation_name(const GraspMap& map);

}  // namespace graspmap::cli
