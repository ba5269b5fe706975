// The real trial for the validation runner: PhysicsTrial with one TrialWorkspace per worker; the
// map's friction and mass for the trials.
// Kept apart from the runner so that the runner links without the physics (tests use fakes).
#include <cmath>
#include <memory>

#include "graspmap/validation.hpp"

namespace graspmap {

TrialFunctionFactory physics_trial_factory(const PhysicsTrial& trial) {
  return [&trial]() -> TrialFunction {
    auto workspace = std::make_shared<TrialWorkspace>();
    return [&trial, workspace](const Eigen::Isometry3d& object_from_wrist, TrialRecord* record) {
      return trial.run(object_from_wrist, *workspace, record);
    };
  };
}

bool use_map_physics(const GraspMap& map, PhysicsParams& params, bool friction_given, bool mass_given) {
  if (!mass_given) {  // maps written before object_mass was stored keep the protocol's 0.2 kg
    const auto it = map.parameters.find("object_mass");
    if (it != map.parameters.end() && std::isfinite(it->second) && it->second > 0)
      params.object_mass = it->second;
  }
  if (friction_given) return true;
  const auto it = map.parameters.find("friction");
  if (it == map.parameters.end() || !std::isfinite(it->second)) return false;
  params.friction = it->second;
  return true;
}

}  // namespace graspmap
