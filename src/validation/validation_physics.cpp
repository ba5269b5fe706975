// The real trial for the validation runner: PhysicsTrial with one TrialWorkspace per worker.
// Kept apart from the runner so that the runner links without the physics (tests use fakes).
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

}  // namespace graspmap
