#pragma once
// The surface the object rests on (a table, the floor): a plane that the open gripper, its
// approach corridor and its closing fingers must clear (docs/map-builder.md, "Support"). Chosen
// from the input (support mode, up axis, a segmented scene's table) and expressed in the object
// frame, where its normal is the frame's z unless the frame was given.
#include <Eigen/Geometry>
#include <cmath>
#include <optional>

#include "graspmap/cloud.hpp"

namespace graspmap {

/// A plane normal . p + offset = 0 with a unit normal pointing from the support into free space
/// ("up"): the object lies where height(p) >= 0.
struct SupportPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0;
  double height(const Eigen::Vector3d& p) const { return normal.dot(p) + offset; }
  /// A finite unit normal (to 1e-9) and a finite offset.
  bool valid() const {
    return normal.allFinite() && std::isfinite(offset) && std::abs(normal.norm() - 1) <= 1e-9;
  }
  /// The same plane in frame b, given b_from_a (the plane is in frame a).
  SupportPlane transformed(const Eigen::Isometry3d& b_from_a) const;
};

/// How the support is chosen (`compute --support`).
enum class SupportMode {
  Auto,    ///< a segmented scene's table; else the lowest point along `up` (see choose_support)
  None,    ///< no support: grasps from every side
  Height,  ///< the plane up . p = height (input frame)
  Plane,   ///< the plane a x + b y + c z + d = 0 (input frame), (a, b, c) toward free space
};

struct SupportParams {
  SupportMode mode = SupportMode::Auto;
  /// The input frame's up direction (normalised here): the support normal of Auto and Height.
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double height = 0;                                    ///< Height: the plane's height along up (m)
  Eigen::Vector4d plane = Eigen::Vector4d(0, 0, 1, 0);  ///< Plane: (a, b, c, d), scaled to a unit normal
};

/// The support of `cloud` (input frame) under `params`, or none. Auto: `table` when a scene was
/// segmented; else, for a single view whose sensor lies below the cloud's lowest point along up
/// (a camera frame, whose up is unknown), none; else the plane through the lowest point along up.
/// Throws graspmap::Error "SupportParams::<field>: ..." for a zero or non-finite up or plane
/// normal, a non-finite height or offset, and when the cloud's centroid lies below the plane.
std::optional<SupportPlane> choose_support(const Cloud& cloud, const SupportParams& params,
                                           const std::optional<SupportPlane>& table = std::nullopt);

}  // namespace graspmap
