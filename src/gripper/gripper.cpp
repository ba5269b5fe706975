// GripperModel geometry (reach). Reading gripper files: src/io/gripper_yaml.cpp.
#include <algorithm>

#include <Eigen/Geometry>

#include "graspmap/gripper.hpp"

namespace graspmap {

namespace {

/// Farthest corner from the origin of the box lo..hi given in the frame (origin, axes).
double farthest_corner(const Eigen::Vector3d& origin, const Eigen::Matrix3d& axes, const Eigen::Vector3d& lo,
                       const Eigen::Vector3d& hi) {
  double r = 0;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d local((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(),
                                (c & 4) ? hi.z() : lo.z());
    r = std::max(r, (origin + axes * local).norm());
  }
  return r;
}

}  // namespace

double GripperModel::reach() const {
  double r = farthest_corner(palm.center, Eigen::Matrix3d::Identity(), -0.5 * palm.size, 0.5 * palm.size);
  for (const Finger& f : fingers) {
    // Finger-local frame at the open pad face centre: u = closing, v = z x u, w = z.
    const Eigen::Vector3d u = f.closing.normalized();
    const Eigen::Vector3d w = Eigen::Vector3d::UnitZ();
    Eigen::Matrix3d axes;
    axes << u, w.cross(u), w;
    // Pad and the volume its face sweeps over the finger's travel.
    const double half_h = 0.5 * f.pad_height;
    r = std::max(r, farthest_corner(f.pad_center, axes, {-f.pad_thickness, -0.5 * f.pad_width, -half_h},
                                    {f.travel, 0.5 * f.pad_width, half_h}));
    // The link, from the palm face (z = 0) to the pad's lower edge, moving with the pad.
    const double link_w = f.link_width > 0 ? f.link_width : f.pad_width;
    const double link_lo = -f.pad_center.z(), link_hi = -half_h;
    if (link_hi > link_lo)
      r = std::max(r, farthest_corner(f.pad_center, axes, {-f.pad_thickness, -0.5 * link_w, link_lo},
                                      {f.travel, 0.5 * link_w, link_hi}));
  }
  return r;
}

}  // namespace graspmap
