#pragma once
// Boxes the contact simulation tests points against, derived once from a GripperModel.
#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "graspmap/gripper.hpp"

namespace graspmap {

/// An axis-aligned box in some local frame, given by its min/max corners.
struct LocalBox {
  Eigen::Vector3d lo, hi;
  Eigen::Vector3d center() const { return 0.5 * (lo + hi); }
  double half_diagonal() const { return 0.5 * (hi - lo).norm(); }
  /// Inside the box grown by `margin` on every side (a negative margin shrinks it).
  bool contains(const Eigen::Vector3d& p, double margin) const {
    return (p.array() > lo.array() - margin).all() && (p.array() < hi.array() + margin).all();
  }
  /// The box grown by `by` on every side (shrunk when `by` is negative).
  LocalBox grown(double by) const { return {lo.array() - by, hi.array() + by}; }
};

/// One finger in its local frame: x = closing direction u (0 at the open pad face),
/// y = v = w x u (pad width), z = w = wrist z (pad height, 0 at the pad centre).
struct FingerGeometry {
  Eigen::Isometry3d wrist_from_local = Eigen::Isometry3d::Identity();
  double travel = 0;          ///< the finger's own stroke
  double sweep_length = 0;    ///< how far its path is searched (2 x travel for symmetric jaws)
  LocalBox pad;               ///< open pad: x in [-thickness, 0]
  LocalBox link;              ///< open link from the palm face to the pad (may be empty)
  Eigen::Vector2d half_face;  ///< pad half width (y) and half height (z)

  /// In the volume swept by the pad face from x = start (exclusive; negative: behind the open
  /// face) to x = length, within the face's cross-section.
  bool in_sweep(const Eigen::Vector3d& p, double start, double length) const {
    return p.x() > start && p.x() <= length && std::abs(p.y()) < half_face.x() &&
           std::abs(p.z()) < half_face.y();
  }
  /// Box holding the open pad and link.
  LocalBox body_box() const;
  /// Box holding the open body and the whole sweep (used for the neighbourhood query).
  LocalBox query_box(double length) const;
  Eigen::Vector3d to_wrist(const Eigen::Vector3d& local) const { return wrist_from_local * local; }
};

struct GripperGeometry {
  LocalBox palm;  ///< in the wrist frame
  std::vector<FingerGeometry> fingers;
  bool symmetric = false;  ///< two opposed fingers closing together

  explicit GripperGeometry(const GripperModel& gripper);
  /// Largest distance from the wrist origin to any box the simulation looks at.
  double reach() const;
};

/// The box extended back along local -z (wrist -z, the reverse approach) by `length`.
inline LocalBox extended_back(LocalBox box, double length) {
  box.lo.z() -= length;
  return box;
}

/// The boxes of the open gripper that must hold no cloud point, in the order the simulation
/// tests them: with an approach corridor (`back` > 0) each finger's body box, then the palm,
/// extended back by `back` (they hold the open pads, links and palm); without one each finger's
/// pad and (non-empty) link, then the palm. Calls fn(finger, box) for each, finger = -1 for the
/// palm (wrist frame; else finger f's local frame), until fn returns true; returns whether it did.
template <class Fn>
bool any_open_gripper_box(const GripperGeometry& geometry, double back, const Fn& fn) {
  for (std::size_t f = 0; f < geometry.fingers.size(); ++f) {
    const FingerGeometry& finger = geometry.fingers[f];
    if (back > 0) {
      if (fn(int(f), extended_back(finger.body_box(), back))) return true;
      continue;
    }
    if (fn(int(f), finger.pad)) return true;
    if (finger.link.hi.z() > finger.link.lo.z() && fn(int(f), finger.link)) return true;
  }
  return fn(-1, back > 0 ? extended_back(geometry.palm, back) : geometry.palm);
}

}  // namespace graspmap
