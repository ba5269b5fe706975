#pragma once
// What `graspmap plan` prints and writes (docs/planning.md): the scene's clusters, the grasps,
// the rejection counts, and the JSON shape of docs/schemas/plan.schema.json.
#include <nlohmann/json.hpp>
#include <string>

#include "graspmap/planner.hpp"

namespace graspmap::cli {

/// The plan as JSON (docs/schemas/plan.schema.json); quaternions (w, x, y, z) as the keys say.
nlohmann::json plan_json(const PlanResult& result, const std::string& input, const std::string& gripper);

/// The table and the clusters, the chosen one marked.
void print_clusters(const PlanResult& result);

/// The map's counts, the rejections by reason, and the grasps or the hint.
void print_plan_text(const PlanResult& result);

}  // namespace graspmap::cli
