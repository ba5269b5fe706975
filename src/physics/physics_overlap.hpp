#pragma once
// Exact penetration depth of the open gripper's boxes into the object's convex pieces, for the
// physics trial's placement test (docs/validation.md, "Placement"). Private to the library.
//
// MuJoCo 2.2.2 collides boxes with meshes through libccd's MPR, whose depth is measured along
// the direction between the two shapes' centres, not the shortest one: a long finger link
// 1 mm clear of a flat box face was reported 5 mm deep. The placement test therefore measures
// the depth itself, by the separating axis theorem, which is exact for convex polyhedra.
#include <Eigen/Geometry>
#include <vector>

#include "geometry/convex_solid.hpp"
#include "graspmap/support.hpp"

namespace graspmap::physics {

/// A box: centre, orientation (columns = its axes) and half sizes.
struct OrientedBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
};

/// A convex polytope prepared for separating-axis tests: its vertices, its distinct face
/// normals and its distinct edge directions (unit vectors, up to sign).
struct ConvexPolytope {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3d> face_normals;
  std::vector<Eigen::Vector3d> edge_directions;
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  ///< bounding box
};

/// From a hull computed by convex_solid (its triangles).
ConvexPolytope make_polytope(const ConvexSolid& solid);

/// Penetration depth of `box` into `poly` (m): the shortest translation that separates them
/// when > 0; when <= 0 they do not overlap and -result is a lower bound of their distance.
double penetration_depth(const OrientedBox& box, const ConvexPolytope& poly);

/// Penetration depth of `box` into the solid sphere (centre, radius): radius minus the signed
/// distance from the centre to the box (negative inside).
double penetration_depth(const OrientedBox& box, const Eigen::Vector3d& center, double radius);

/// Depth of `box` below `plane` (m): minus the height of its lowest corner (<= 0: above it).
double penetration_depth(const OrientedBox& box, const SupportPlane& plane);

}  // namespace graspmap::physics
