#pragma once
// Helpers shared by the physics trial tests.
#include <string>

#include "graspmap/physics.hpp"

namespace graspmap::test {

/// A shorter protocol (about 1.8 s simulated instead of 5.3 s) for the tests that check
/// bookkeeping rather than grasp quality: the shake 3 times faster with amplitudes 9 times
/// smaller, so its accelerations stay those of the default protocol.
inline PhysicsParams short_protocol() {
  PhysicsParams p;
  p.lift_time = 0.3;
  p.hold_time = 0.2;
  p.shake_frequency *= 3;
  p.shake_translation /= 9;
  p.shake_rotation /= 9;
  return p;
}

/// A trial's result in one line, for failure messages.
inline std::string describe(const TrialResult& r) {
  return std::string(to_string(r.outcome)) + " slip " + std::to_string(r.slip) + " pads " +
         std::to_string(r.pads_in_contact) + " t " + std::to_string(r.sim_time) + " '" + r.detail + "'";
}

}  // namespace graspmap::test
