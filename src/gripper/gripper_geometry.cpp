#include "gripper/gripper_geometry.hpp"

#include <algorithm>

namespace graspmap {

namespace {

double farthest_corner(const Eigen::Isometry3d& frame, const LocalBox& box) {
  double r = 0;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? box.hi.x() : box.lo.x(), (c & 2) ? box.hi.y() : box.lo.y(),
                                 (c & 4) ? box.hi.z() : box.lo.z());
    r = std::max(r, (frame * corner).norm());
  }
  return r;
}

FingerGeometry make_finger(const Finger& f, bool symmetric) {
  FingerGeometry g;
  const Eigen::Vector3d u = f.closing.normalized();
  const Eigen::Vector3d w = Eigen::Vector3d::UnitZ();
  g.wrist_from_local.linear() << u, w.cross(u), w;
  g.wrist_from_local.translation() = f.pad_center;
  g.travel = f.travel;
  g.sweep_length = symmetric ? 2 * f.travel : f.travel;
  g.half_face = {0.5 * f.pad_width, 0.5 * f.pad_height};
  g.pad.lo = {-f.pad_thickness, -0.5 * f.pad_width, -0.5 * f.pad_height};
  g.pad.hi = {0, 0.5 * f.pad_width, 0.5 * f.pad_height};
  const double link_half = 0.5 * (f.link_width > 0 ? f.link_width : f.pad_width);
  g.link.lo = {-f.pad_thickness, -link_half, -f.pad_center.z()};  // from the palm face (z = 0)
  g.link.hi = {0, link_half, -0.5 * f.pad_height};
  if (g.link.hi.z() <= g.link.lo.z()) g.link.hi.z() = g.link.lo.z();  // pad starts at the palm
  return g;
}

}  // namespace

LocalBox FingerGeometry::body_box() const { return {pad.lo.cwiseMin(link.lo), pad.hi.cwiseMax(link.hi)}; }

LocalBox FingerGeometry::query_box(double length) const {
  LocalBox q = body_box();
  q.hi.x() = std::max(q.hi.x(), length);
  return q;
}

GripperGeometry::GripperGeometry(const GripperModel& gripper) {
  palm.lo = gripper.palm.center - 0.5 * gripper.palm.size;
  palm.hi = gripper.palm.center + 0.5 * gripper.palm.size;
  symmetric = gripper.closing == Closing::Symmetric && gripper.fingers.size() == 2 &&
              gripper.fingers[0].closing.normalized().dot(gripper.fingers[1].closing.normalized()) < -0.999;
  for (const Finger& f : gripper.fingers) fingers.push_back(make_finger(f, symmetric));
}

double GripperGeometry::reach() const {
  double r = farthest_corner(Eigen::Isometry3d::Identity(), palm);
  for (const FingerGeometry& f : fingers)
    r = std::max(r, farthest_corner(f.wrist_from_local, f.query_box(f.sweep_length)));
  return r;
}

}  // namespace graspmap
