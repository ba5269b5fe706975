// Convex hulls and mass properties (src/geometry/convex_solid.hpp).
// Qhull is used through its reentrant C API with its own qhT per call and messages sent to
// /dev/null, as in src/grasp/wrench.cpp; any Qhull failure means "no solid".
#include "geometry/convex_solid.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace graspmap {
namespace {

FILE* null_file() {
  static FILE* f = std::fopen("/dev/null", "w");  // FILE streams lock internally
  return f;
}

/// Integral of x x^T over the tetrahedron (a, b, c, d): V/20 (sum v v^T + s s^T), s = sum v.
Eigen::Matrix3d tetra_second_moment(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c, const Eigen::Vector3d& d, double volume) {
  const Eigen::Vector3d s = a + b + c + d;
  const Eigen::Matrix3d sum = a * a.transpose() + b * b.transpose() + c * c.transpose() + d * d.transpose();
  return volume / 20.0 * (sum + s * s.transpose());
}

}  // namespace

bool convex_solid(const std::vector<Eigen::Vector3d>& points, ConvexSolid& out, double tolerance) {
  out = ConvexSolid{};
  const int n = int(points.size());
  if (n < 4) return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= double(n);
  std::vector<double> coords(std::size_t(n) * 3);  // centred, for precision
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) coords[std::size_t(i) * 3 + k] = points[std::size_t(i)][k] - mean[k];

  auto qh_owner = std::make_unique<qhT>();
  qhT* qh = qh_owner.get();
  FILE* err = null_file();
  qh_zero(qh, err);
  // Triangulated output (every facet a triangle); W: minimum distance outside to add a point.
  char cmd[64];
  std::snprintf(cmd, sizeof cmd, tolerance > 0 ? "qhull Qt W%.9g" : "qhull Qt", tolerance);
  bool ok = qh_new_qhull(qh, 3, n, coords.data(), False, cmd, nullptr, err) == 0;
  std::vector<std::array<int, 3>> triangles;
  if (ok) {
    vertexT* vertex;
    FORALLvertices { out.vertices.push_back(points[std::size_t(qh_pointid(qh, vertex->point))]); }
    facetT* facet;
    FORALLfacets {
      if (qh_setsize(qh, facet->vertices) != 3) continue;
      std::array<int, 3> t{};
      for (int k = 0; k < 3; ++k)
        t[std::size_t(k)] = qh_pointid(qh, static_cast<vertexT*>(facet->vertices->e[k].p)->point);
      triangles.push_back(t);
    }
    ok = out.vertices.size() >= 4 && triangles.size() >= 4;
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (!ok) return false;

  // Sorted vertices: the output does not depend on Qhull's internal order.
  std::sort(out.vertices.begin(), out.vertices.end(), [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  // Cone of tetrahedra from an interior point (the vertex mean) over the hull's triangles.
  Eigen::Vector3d inner = Eigen::Vector3d::Zero();
  for (const auto& v : out.vertices) inner += v - mean;
  inner /= double(out.vertices.size());
  double volume = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const auto& t : triangles) {
    const Eigen::Vector3d a = points[std::size_t(t[0])] - mean, b = points[std::size_t(t[1])] - mean,
                          c = points[std::size_t(t[2])] - mean;
    const double v = std::abs((a - inner).dot((b - inner).cross(c - inner))) / 6.0;
    volume += v;
    first += v * 0.25 * (a + b + c + inner);
    second += tetra_second_moment(a, b, c, inner, v);
  }
  if (!(volume > 0) || !std::isfinite(volume)) return false;
  for (const auto& t : triangles)
    out.triangles.push_back(
        {points[std::size_t(t[0])], points[std::size_t(t[1])], points[std::size_t(t[2])]});
  const Eigen::Vector3d centroid_local = first / volume;
  out.volume = volume;
  out.centroid = centroid_local + mean;
  // Back to the original origin: integral of (y + m)(y + m)^T over the solid.
  out.second_moment = second + volume * (centroid_local * mean.transpose() +
                                         mean * centroid_local.transpose() + mean * mean.transpose());
  return true;
}

MassProperties uniform_mass(const std::vector<ConvexSolid>& solids, double mass) {
  MassProperties mp;
  double volume = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const auto& s : solids) {
    volume += s.volume;
    first += s.volume * s.centroid;
    second += s.second_moment;
  }
  if (!(volume > 0)) return mp;
  const double density = mass / volume;
  mp.mass = mass;
  mp.com = first / volume;
  // Second moment about the centre of mass, then I = tr(C) 1 - C.
  const Eigen::Matrix3d c = density * second - mass * mp.com * mp.com.transpose();
  mp.inertia = c.trace() * Eigen::Matrix3d::Identity() - c;
  return mp;
}

MassProperties sphere_set_mass(const std::vector<Eigen::Vector3d>& centers, double radius, double mass) {
  MassProperties mp;
  if (centers.empty()) return mp;
  const double each = mass / double(centers.size());
  mp.mass = mass;
  for (const auto& p : centers) mp.com += p;
  mp.com /= double(centers.size());
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (const auto& p : centers) c += each * (p - mp.com) * (p - mp.com).transpose();
  // A solid sphere's own second moment: m r^2 / 5 along each axis.
  c += mass * radius * radius / 5.0 * Eigen::Matrix3d::Identity();
  mp.inertia = c.trace() * Eigen::Matrix3d::Identity() - c;
  return mp;
}

}  // namespace graspmap
