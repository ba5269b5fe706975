#pragma once
// Observed and unobserved space of a single-view cloud (docs/observation.md). A cloud seen from
// one viewpoint tells what is in front of its visible surface (free: the sensor looked through
// it) but nothing about what lies behind that surface or outside the field of view. The
// observation model is a depth buffer over directions from the viewpoint; a map cell's flags say
// which fingers close through space the sensor did not observe.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "graspmap/gripper.hpp"

namespace graspmap {

struct ObservationParams {
  bool enabled = true;  ///< compute the flags when the object has a viewpoint
  /// Bin side = bin_factor x the points' angular spacing (point spacing / median range).
  double bin_factor = 1.5;
  int dilation = 1;  ///< empty bins take the nearest range of the bins within this many
  /// A point farther than the observed surface by more than this is behind it (m); 0 = 3 x the
  /// point spacing, so that a pad resting on the seen surface is not flagged.
  double tolerance = 0;
  /// The observed extent: the points' angular bounding box grown by this much, measured at their
  /// median range (m). Beyond it nothing was seen (outside the field of view). 0 = the gripper's
  /// reach (build_map), i.e. the sensor is assumed to have seen around the object's silhouette.
  double fov_margin = 0;
  int face_points = 3;   ///< samples per side of a pad's contact face (>= 2; corners included)
  double path_step = 0;  ///< sample step along a closing path (m); 0 = the point spacing
  /// A direction whose bin holds no measured range (after dilation) is unobserved (OutsideView)
  /// instead of free: for a whole scene, where an empty pixel is one the camera got no depth for
  /// (the planner's unobserved space); an object's own cloud leaves it false (it saw past the object).
  bool empty_unobserved = false;
};

/// What the sensor saw at a point.
enum class Visibility : std::uint8_t {
  Free,         ///< in front of the observed surface, or a direction where the sensor saw past the object
  Surface,      ///< within the tolerance of the observed surface
  Behind,       ///< behind the observed surface: unobserved
  OutsideView,  ///< outside the observed angular extent (or behind the sensor): unobserved
};

/// Depth buffer of a cloud seen from `viewpoint`: gnomonic (pinhole) projection about the axis
/// viewpoint -> centroid, square bins, each keeping the nearest and farthest observed range
/// (a point is behind the surface when it is farther than the farthest by the tolerance). Built once,
/// read-only afterwards (safe to share between threads).
class ObservationModel {
 public:
  /// `points` and `viewpoint` in the same frame; `spacing` is the points' typical spacing (m),
  /// `fov_margin` the resolved margin (m, >= 0). Points behind the sensor's image plane cannot
  /// have been seen from it and are ignored. Throws graspmap::Error when the viewpoint is not
  /// finite, coincides with the centroid, or no point lies in front of it.
  ObservationModel(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& viewpoint,
                   double spacing, double fov_margin, const ObservationParams& params = {});

  Visibility classify(const Eigen::Vector3d& q) const;
  bool unobserved(const Eigen::Vector3d& q) const {
    const Visibility v = classify(q);
    return v == Visibility::Behind || v == Visibility::OutsideView;
  }

  /// Per-finger flags of a wrist pose: bit i is set when finger i's pad contact face, swept from
  /// its open position over travels[i] (m) along its closing direction, passes an unobserved
  /// point (face_points x face_points samples across the face, every path_step along the path).
  /// Fingers from the 8th on share bit 7.
  std::uint8_t finger_flags(const GripperModel& gripper, const Eigen::Isometry3d& object_from_wrist,
                            const std::vector<double>& travels) const;

  const Eigen::Vector3d& viewpoint() const { return viewpoint_; }
  const Eigen::Vector3d& axis() const { return axis_; }  ///< unit, viewpoint -> centroid
  double tolerance() const { return tolerance_; }        ///< m
  double bin_size() const { return bin_; }               ///< gnomonic units (about radians)
  double path_step() const { return path_step_; }        ///< m
  int face_points() const { return face_points_; }
  double fov_margin() const { return fov_margin_; }  ///< m
  int bins_u() const { return nu_; }
  int bins_v() const { return nv_; }
  std::size_t filled_bins() const;  ///< bins with an observed range (after dilation)

 private:
  /// True when any sample of the segment d0 + s u, s in [0, length], is unobserved; d0 and u in
  /// view coordinates (components along axis, b1, b2; d relative to the viewpoint).
  bool segment_unobserved(const Eigen::Vector3d& d0, const Eigen::Vector3d& u, double length) const;
  /// A point in view coordinates (along axis, b1, b2; relative to the viewpoint).
  Visibility classify_view(const Eigen::Vector3d& d) const;
  Eigen::Vector3d to_view(const Eigen::Vector3d& v) const { return {v.dot(axis_), v.dot(b1_), v.dot(b2_)}; }

  Eigen::Vector3d viewpoint_, axis_, b1_, b2_;
  double bin_ = 0, inv_bin_ = 0;
  double u0_ = 0, v0_ = 0;  ///< gnomonic coordinates of the lower corner of bin (0, 0)
  int nu_ = 0, nv_ = 0;
  Eigen::Vector2d extent_lo_, extent_hi_;  ///< observed angular extent (gnomonic)
  std::vector<double> near2_, far2_;  ///< per bin: (nearest - tol)^2, (farthest + tol)^2; far2 < 0: empty
  double tolerance_ = 0, path_step_ = 0, fov_margin_ = 0;
  int face_points_ = 3;
  bool empty_unobserved_ = false;
};

}  // namespace graspmap
