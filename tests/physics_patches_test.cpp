// The surface-patch collision model of a cloud (surface_patches_from_points, docs/validation.md):
// on a box and a cylinder sampled with exact normals, every piece lies inside the solid within the
// thickness of its surface, the sampled surface is covered without gaps, and its errors are named.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "analytic_shapes.hpp"
#include "geometry/convex_solid.hpp"
#include "graspmap/error.hpp"
#include "graspmap/physics.hpp"

namespace graspmap {
namespace {

constexpr double kSpacing = 0.01, kThickness = 0.03;  // validate's defaults

/// Outward face planes (n, d: n . x <= d inside) of one convex piece.
std::vector<std::pair<Eigen::Vector3d, double>> planes_of(const std::vector<Eigen::Vector3d>& piece) {
  ConvexSolid solid;
  EXPECT_TRUE(convex_solid(piece, solid));
  std::vector<std::pair<Eigen::Vector3d, double>> planes;
  for (const auto& t : solid.triangles) {
    Eigen::Vector3d n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
    if (n.dot(t[0] - solid.centroid) < 0) n = -n;
    planes.emplace_back(n, n.dot(t[0]));
  }
  return planes;
}

/// Checks the model of `cloud` against the solid's signed distance `sd` (negative inside):
/// every vertex of every piece within [-thickness, 0] of the surface (up to 1e-9), and every
/// point of `probe` (other surface samples) moved `depth` inward inside some piece.
void expect_faithful(const Cloud& cloud, const Cloud& probe, double depth,
                     const std::function<double(const Eigen::Vector3d&)>& sd) {
  const ObjectGeometry g = surface_patches_from_points(cloud.points, cloud.normals, kSpacing, kThickness);
  ASSERT_FALSE(g.hulls.empty());
  EXPECT_TRUE(g.shell);
  EXPECT_TRUE(g.sphere_centers.empty());
  double outside = -1, inside = 1;
  for (const auto& piece : g.hulls)
    for (const Eigen::Vector3d& v : piece)
      outside = std::max(outside, sd(v)), inside = std::min(inside, sd(v));
  EXPECT_LE(outside, 1e-9) << "a piece pokes out of the solid";
  EXPECT_GE(inside, -kThickness - 1e-9) << "a piece reaches deeper than the thickness";
  std::vector<std::vector<std::pair<Eigen::Vector3d, double>>> planes;
  for (const auto& piece : g.hulls) planes.push_back(planes_of(piece));
  std::size_t uncovered = 0;
  for (std::size_t i = 0; i < probe.points.size(); ++i) {
    const Eigen::Vector3d q = probe.points[i] - depth * probe.normals[i];
    const bool covered = std::any_of(planes.begin(), planes.end(), [&](const auto& piece) {
      return std::all_of(piece.begin(), piece.end(),
                         [&](const auto& pl) { return pl.first.dot(q) <= pl.second + 1e-9; });
    });
    uncovered += !covered;
  }
  EXPECT_EQ(uncovered, 0u) << "of " << probe.points.size() << " probe points " << depth
                           << " m under the surface";
}

TEST(SurfacePatches, BoxModelLiesOnItsSurface) {
  const Eigen::Vector3d size(0.04, 0.06, 0.05), h = 0.5 * size;
  const auto sd = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = p.cwiseAbs() - h;
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
  };
  // Sampled every 1.5 mm; probed on another grid (1.1 mm), 0.01 mm under the faces: the
  // flat faces of the pieces lie on the box's faces.
  expect_faithful(test::box_cloud(size, 0.0015), test::box_cloud(size, 0.0011), 1e-5, sd);
}

TEST(SurfacePatches, CylinderModelLiesOnItsSurface) {
  const double r = 0.033, height = 0.1;
  const auto sd = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d q(p.head<2>().norm() - r, std::abs(p.z()) - 0.5 * height);
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
  };
  // Between rings 1.5 mm apart the chords of the side lie (1.5 mm)^2 / (8 r) = 0.009 mm inside
  // the circle: probes 0.02 mm under the surface are inside the model.
  expect_faithful(test::cylinder_cloud(r, height, 0.0015), test::cylinder_cloud(r, height, 0.0011), 2e-5, sd);
}

TEST(SurfacePatches, PiecesOfAThinWallStayInsideIt) {
  // A plate 4 mm thick: the pieces reach half the wall (2 mm) inward from each face, not the
  // 3 cm of kThickness, so none pokes out of the other face.
  const Eigen::Vector3d size(0.004, 0.06, 0.05), h = 0.5 * size;
  const auto sd = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = p.cwiseAbs() - h;
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
  };
  expect_faithful(test::box_cloud(size, 0.0015), test::box_cloud(size, 0.0011), 1e-5, sd);
  const Cloud plate = test::box_cloud(size, 0.0015);
  const ObjectGeometry g = surface_patches_from_points(plate.points, plate.normals, kSpacing, kThickness);
  for (const auto& piece : g.hulls)
    for (const Eigen::Vector3d& v : piece) ASSERT_LE(std::abs(v.x()), h.x() + 1e-9);
}

TEST(SurfacePatches, PiecesAreFewAndOverlap) {
  const Cloud box = test::box_cloud({0.04, 0.06, 0.05}, 0.0015);
  const ObjectGeometry g = surface_patches_from_points(box.points, box.normals, kSpacing, kThickness);
  // Seeds at least 1 cm apart on 0.0148 m^2 of surface, every point within 1 cm of one: at most
  // area / (pi (5 mm)^2) of them, at least area / (pi (1 cm)^2).
  EXPECT_LE(g.hulls.size(), std::size_t(0.0148 / (M_PI * 0.005 * 0.005)));
  EXPECT_GE(g.hulls.size(), std::size_t(0.0148 / (M_PI * 0.01 * 0.01)));
  EXPECT_NE(g.source.find("surface patches"), std::string::npos) << g.source;
}

TEST(SurfacePatches, BadInputIsNamed) {
  const Cloud box = test::box_cloud({0.04, 0.06, 0.05}, 0.005);
  const auto message = [&](const std::function<void()>& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(
      message([&] { surface_patches_from_points(box.points, box.normals, 0, kThickness); }).find("spacing"),
      std::string::npos);
  EXPECT_NE(
      message([&] { surface_patches_from_points(box.points, box.normals, kSpacing, -1); }).find("thickness"),
      std::string::npos);
  EXPECT_NE(message([&] { surface_patches_from_points({}, {}, kSpacing, kThickness); }).find("no points"),
            std::string::npos);
  std::vector<Eigen::Vector3d> normals = box.normals;
  normals[3] = Eigen::Vector3d::Zero();
  EXPECT_NE(message([&] {
              surface_patches_from_points(box.points, normals, kSpacing, kThickness);
            }).find("normal 3 is not a unit vector"),
            std::string::npos);
  normals.pop_back();
  EXPECT_NE(message([&] {
              surface_patches_from_points(box.points, normals, kSpacing, kThickness);
            }).find("normals for"),
            std::string::npos);
}

}  // namespace
}  // namespace graspmap
