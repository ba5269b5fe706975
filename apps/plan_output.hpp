#pragma once
// What `graspmap plan` prints and writes (docs/planning.md): the scene's clusters, the grasps,
// the rejection counts, and the JSON shape of docs/schemas/plan.schema.json.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "graspmap/planner.hpp"

namespace graspmap::cli {

/// The plan as JSON (docs/schemas/plan.schema.json); quaternions (w, x, y, z) as the keys say.
nlohmann::json plan_json(const PlanResult& result, const std::string& input, const std::string& gripper);

/// `plan --all` as JSON: the scene of `scene` (any of the results, or the segmentation alone when
/// no cluster stands on the table), then `plans`, one per result, and the timings.
nlohmann::json plan_all_json(const std::vector<PlanResult>& results, const PlanResult& scene,
                             const std::string& input, const std::string& gripper, double total_seconds);

/// The table and the clusters, the chosen one marked.
void print_clusters(const PlanResult& result);

/// The map's counts, the rejections by reason, the grasps or the hint, and the regions if any.
void print_plan_text(const PlanResult& result);

/// The grasps, one line each (world frame; quaternions w, x, y, z).
void print_grasps(const PlanResult& result);

/// The pose regions, one line each.
void print_regions(const PlanResult& result);

}  // namespace graspmap::cli
