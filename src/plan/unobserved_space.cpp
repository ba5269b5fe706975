// The space the camera did not see as an obstacle for a grasp (include/graspmap/unobserved_space.hpp).
#include "graspmap/unobserved_space.hpp"

#include <algorithm>
#include <cmath>

#include "gripper/gripper_geometry.hpp"

namespace graspmap {

namespace {

ObservationParams scene_observation(double tolerance) {
  ObservationParams p;
  p.tolerance = tolerance;
  p.empty_unobserved = true;  // an empty pixel: no depth there, nothing known
  return p;
}

// Calls fn(point) for sample points on the faces of `box` (local frame; world = frame * local),
// `step` apart at most along each side, corners included, until fn returns true.
template <class Fn>
bool any_face_sample(const LocalBox& box, const Eigen::Isometry3d& world_from_local, double step,
                     const Fn& fn) {
  const Eigen::Vector3d size = box.hi - box.lo;
  int n[3];
  for (int a = 0; a < 3; ++a) n[a] = std::max(1, int(std::ceil(std::max(0.0, size[a]) / step)));
  for (int i = 0; i <= n[0]; ++i)
    for (int j = 0; j <= n[1]; ++j)
      for (int k = 0; k <= n[2]; ++k) {
        const bool face = i == 0 || i == n[0] || j == 0 || j == n[1] || k == 0 || k == n[2];
        if (!face) {
          k = n[2] - 1;  // jump to the far face along z
          continue;
        }
        const Eigen::Vector3d local(box.lo.x() + size.x() * i / n[0], box.lo.y() + size.y() * j / n[1],
                                    box.lo.z() + size.z() * k / n[2]);
        if (fn(world_from_local * local)) return true;
      }
  return false;
}

}  // namespace

UnobservedSpace::UnobservedSpace(const std::vector<Eigen::Vector3d>& scene, const Eigen::Vector3d& camera,
                                 double spacing, double tolerance, const Eigen::AlignedBox3d& object_box,
                                 double object_margin, const GripperModel& gripper, double approach_clearance,
                                 double step)
    : model_(scene, camera, spacing, 0.0, scene_observation(tolerance)),
      exempt_(object_box.min().array() - object_margin, object_box.max().array() + object_margin),
      geometry_(std::make_unique<GripperGeometry>(gripper)),
      clearance_(approach_clearance),
      step_(step) {}

UnobservedSpace::~UnobservedSpace() = default;
UnobservedSpace::UnobservedSpace(UnobservedSpace&&) noexcept = default;

bool UnobservedSpace::blocks(const Eigen::Isometry3d& world_from_wrist,
                             const std::vector<float>& travels) const {
  const auto unseen = [&](const Eigen::Vector3d& p) { return model_.unobserved(p); };
  const auto unseen_finger = [&](const Eigen::Vector3d& p) {
    return !exempt_.contains(p) && model_.unobserved(p);
  };
  // The palm and its corridor first: no exemption.
  if (any_face_sample(extended_back(geometry_->palm, clearance_), world_from_wrist, step_, unseen))
    return true;
  for (std::size_t f = 0; f < geometry_->fingers.size(); ++f) {
    const FingerGeometry& finger = geometry_->fingers[f];
    const Eigen::Isometry3d world_from_local = world_from_wrist * finger.wrist_from_local;
    if (any_face_sample(extended_back(finger.body_box(), clearance_), world_from_local, step_, unseen_finger))
      return true;
    LocalBox swept = finger.pad;  // the pad from its open position to where it stops
    swept.hi.x() += f < travels.size() ? std::max(0.0, double(travels[f])) : 0.0;
    if (any_face_sample(swept, world_from_local, step_, unseen_finger)) return true;
  }
  return false;
}

}  // namespace graspmap
