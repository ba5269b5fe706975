#pragma once
// The space a depth camera did not see, as an obstacle for a planned grasp (docs/planning.md,
// "Unobserved space"): behind the observed surfaces as seen from the camera, and outside the
// camera's view. Built once per scene from a depth image of the capture (the observation model of
// observation.hpp over every scene point), read-only afterwards (safe to share between threads).
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "graspmap/gripper.hpp"
#include "graspmap/observation.hpp"

namespace graspmap {

struct GripperGeometry;  // boxes derived from the gripper model (src/gripper/gripper_geometry.hpp)

/// The rule (a robot's view: never drive the palm into space that may hold an obstacle; the
/// fingers must reach around the object into its own occluded back side):
/// * the palm and its approach corridor must lie wholly in observed space;
/// * the fingers (open, with their corridor, and each pad swept to where it stops) may enter
///   unobserved space only within `object_margin` of the object cluster's bounding box (world
///   axes): there the unseen space is most likely the object's own back.
/// Boxes are tested at sample points on their faces every `step` (m; corners included): unobserved
/// space reaches outward without bound (a shadow, or beyond the view), so a box that holds some of
/// it has some on its boundary.
class UnobservedSpace {
 public:
  /// `scene` and `camera` (the viewpoint) in the world frame; `spacing` the points' typical
  /// spacing at their median range (m, the depth image's pixel), `tolerance` how far behind the
  /// observed surface a point is still on it (m). Throws graspmap::Error as ObservationModel.
  UnobservedSpace(const std::vector<Eigen::Vector3d>& scene, const Eigen::Vector3d& camera, double spacing,
                  double tolerance, const Eigen::AlignedBox3d& object_box, double object_margin,
                  const GripperModel& gripper, double approach_clearance, double step = 0.005);
  ~UnobservedSpace();
  UnobservedSpace(UnobservedSpace&&) noexcept;

  /// True when the camera did not see `p` (world): behind an observed surface by more than the
  /// tolerance, in a pixel with no measurement, or outside the view.
  bool unobserved(const Eigen::Vector3d& p) const { return model_.unobserved(p); }
  /// True when the grasp at world_from_wrist, its fingers stopped after `travels` (m), breaks the
  /// rule above.
  bool blocks(const Eigen::Isometry3d& world_from_wrist, const std::vector<float>& travels) const;

  const ObservationModel& model() const { return model_; }

 private:
  ObservationModel model_;
  Eigen::AlignedBox3d exempt_;  ///< the object's box grown by the margin
  std::unique_ptr<GripperGeometry> geometry_;
  double clearance_ = 0, step_ = 0.005;
};

}  // namespace graspmap
