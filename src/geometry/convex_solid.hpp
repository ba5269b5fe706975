#pragma once
// Convex hulls of 3-D point sets with their solid mass properties: the object's mass estimate
// (friction_load) and the physics trial's inertia (docs/validation.md, "Trial protocol and
// physics model"). Private to the library.
#include <Eigen/Core>
#include <array>
#include <vector>

namespace graspmap {

/// A solid convex polyhedron of unit density.
struct ConvexSolid {
  std::vector<Eigen::Vector3d> vertices;  ///< the hull's vertices only (a subset of the input)
  std::vector<std::array<Eigen::Vector3d, 3>> triangles;  ///< the hull's faces (Qhull's triangulation)
  double volume = 0;                                      ///< m^3
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second_moment = Eigen::Matrix3d::Zero();  ///< integral of x x^T dV (about the origin)
};

/// Convex hull of `points` (reentrant Qhull, triangulated). Returns false for fewer than 4
/// points, flat or otherwise degenerate input, or when Qhull fails. With `tolerance` > 0 the
/// hull is simplified: a point is added only when it lies more than `tolerance` outside the
/// hull built so far (Qhull's W option), so every input point is within about `tolerance` of
/// the result, which is inside the exact hull.
bool convex_solid(const std::vector<Eigen::Vector3d>& points, ConvexSolid& out, double tolerance = 0);

/// Mass properties of a rigid body: mass, centre of mass, inertia tensor about the centre of mass.
struct MassProperties {
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

/// Uniform density over the union of the (assumed disjoint) solids, scaled to `mass`.
MassProperties uniform_mass(const std::vector<ConvexSolid>& solids, double mass);

/// `mass` spread equally over solid spheres of `radius` centred at `centers`.
MassProperties sphere_set_mass(const std::vector<Eigen::Vector3d>& centers, double radius, double mass);

}  // namespace graspmap
