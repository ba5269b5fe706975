// Separating-axis penetration depth (src/physics/physics_overlap.hpp).
#include "physics/physics_overlap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace graspmap::physics {
namespace {

/// Appends `d` (normalised) unless it or its opposite is already in `dirs` (within ~1e-6 rad).
void add_direction(std::vector<Eigen::Vector3d>& dirs, const Eigen::Vector3d& d) {
  const double n = d.norm();
  if (!(n > 1e-12)) return;
  const Eigen::Vector3d u = d / n;
  for (const auto& e : dirs)
    if (std::abs(e.dot(u)) > 1 - 1e-12) return;
  dirs.push_back(u);
}

/// Overlap of the two shapes' projections on unit axis `a` (negative: a gap).
double overlap_on(const Eigen::Vector3d& a, const OrientedBox& box, const ConvexPolytope& poly) {
  const double c = a.dot(box.center);
  const double r = box.half.x() * std::abs(a.dot(box.axes.col(0))) +
                   box.half.y() * std::abs(a.dot(box.axes.col(1))) +
                   box.half.z() * std::abs(a.dot(box.axes.col(2)));
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& v : poly.vertices) {
    const double p = a.dot(v);
    lo = std::min(lo, p), hi = std::max(hi, p);
  }
  return std::min(hi - (c - r), (c + r) - lo);
}

}  // namespace

ConvexPolytope make_polytope(const ConvexSolid& solid) {
  ConvexPolytope p;
  p.vertices = solid.vertices;
  p.lo = p.hi = p.vertices.empty() ? Eigen::Vector3d::Zero() : p.vertices.front();
  for (const auto& v : p.vertices) p.lo = p.lo.cwiseMin(v), p.hi = p.hi.cwiseMax(v);
  for (const auto& t : solid.triangles) {
    add_direction(p.face_normals, (t[1] - t[0]).cross(t[2] - t[0]));
    for (int k = 0; k < 3; ++k)
      add_direction(p.edge_directions, t[std::size_t((k + 1) % 3)] - t[std::size_t(k)]);
  }
  return p;
}

double penetration_depth(const OrientedBox& box, const ConvexPolytope& poly) {
  // Quick reject: the polytope's bounding box against the box's world bounding box.
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) extent += (box.axes.col(k) * box.half[k]).cwiseAbs();
  double depth = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const double o =
        std::min(poly.hi[k] - (box.center[k] - extent[k]), (box.center[k] + extent[k]) - poly.lo[k]);
    if (o <= 0) return o;
  }
  const auto axis = [&](const Eigen::Vector3d& a) {
    const double o = overlap_on(a, box, poly);
    depth = std::min(depth, o);
    return o > 0;
  };
  for (int k = 0; k < 3; ++k)
    if (!axis(box.axes.col(k))) return depth;
  for (const auto& n : poly.face_normals)
    if (!axis(n)) return depth;
  for (int k = 0; k < 3; ++k)
    for (const auto& e : poly.edge_directions) {
      const Eigen::Vector3d a = box.axes.col(k).cross(e);
      const double n = a.norm();
      if (n < 1e-9) continue;
      if (!axis(a / n)) return depth;
    }
  return depth;
}

double penetration_depth(const OrientedBox& box, const Eigen::Vector3d& center, double radius) {
  const Eigen::Vector3d local = box.axes.transpose() * (center - box.center);
  const Eigen::Vector3d q = local.cwiseAbs() - box.half;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return radius - (outside + inside);
}

double penetration_depth(const OrientedBox& box, const SupportPlane& plane) {
  const double reach = box.half.x() * std::abs(plane.normal.dot(box.axes.col(0))) +
                       box.half.y() * std::abs(plane.normal.dot(box.axes.col(1))) +
                       box.half.z() * std::abs(plane.normal.dot(box.axes.col(2)));
  return reach - plane.height(box.center);
}

}  // namespace graspmap::physics
