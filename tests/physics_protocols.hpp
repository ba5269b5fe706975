#pragma once
// Helpers shared by the physics trial tests: short protocols, box objects, result lines.
#include <Eigen/Core>
#include <string>
#include <vector>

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

/// The 8 corners of an axis-aligned box of full sizes `size` centred at `center`.
inline std::vector<Eigen::Vector3d> box_corners(const Eigen::Vector3d& size,
                                                const Eigen::Vector3d& center = Eigen::Vector3d::Zero()) {
  std::vector<Eigen::Vector3d> corners;
  for (int c = 0; c < 8; ++c)
    corners.push_back(center + Eigen::Vector3d((c & 1 ? 0.5 : -0.5) * size.x(),
                                               (c & 2 ? 0.5 : -0.5) * size.y(),
                                               (c & 4 ? 0.5 : -0.5) * size.z()));
  return corners;
}

/// A box centred at the origin as one convex hull of its 8 corners.
inline ObjectGeometry box_object(const Eigen::Vector3d& size) {
  ObjectGeometry g;
  g.hulls.push_back(box_corners(size));
  g.source = "test box";
  return g;
}

/// A trial's result in one line, for failure messages.
inline std::string describe(const TrialResult& r) {
  return std::string(to_string(r.outcome)) + " slip " + std::to_string(r.slip) + " pads " +
         std::to_string(r.pads_in_contact) + " t " + std::to_string(r.sim_time) + " '" + r.detail + "'";
}

}  // namespace graspmap::test
