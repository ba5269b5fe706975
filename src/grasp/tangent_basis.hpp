#pragma once
// An orthonormal basis of the plane normal to a unit vector (private to the library).
#include <Eigen/Geometry>
#include <cmath>

namespace graspmap {

/// Tangent basis of the wrench conventions: t = normalize(n x a), b = n x t, with a the x axis
/// (the y axis when n is nearly along x); (t, b, n) is right-handed.
inline void tangent_basis(const Eigen::Vector3d& n, Eigen::Vector3d& t, Eigen::Vector3d& b) {
  const Eigen::Vector3d a = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  t = n.cross(a).normalized();
  b = n.cross(t);
}

}  // namespace graspmap
