// The convex pieces of a cloud (convex_pieces_from_points, docs/validation.md): on a box, a
// cylinder, a thin plate and an L-shaped solid sampled with exact normals, every piece lies inside
// the solid (or within the concavity of it, for the L), the sampled surface is covered without
// gaps, a convex solid is one piece and a concave one several, and bad input is named.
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

constexpr double kConcavity = 0.005, kThickness = 0.03;  // validate's defaults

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
/// every vertex of every piece within [-thickness, outside] of the surface (up to 1e-9), and
/// every point of `probe` (other surface samples) moved `depth` inward inside some piece.
/// Returns the number of pieces.
std::size_t expect_faithful(const Cloud& cloud, const Cloud& probe, double depth,
                            const std::function<double(const Eigen::Vector3d&)>& sd, double outside_max = 0) {
  const ObjectGeometry g = convex_pieces_from_points(cloud.points, cloud.normals, kConcavity, kThickness);
  EXPECT_FALSE(g.hulls.empty());
  EXPECT_TRUE(g.sphere_centers.empty());
  double outside = -1, inside = 1;
  for (const auto& piece : g.hulls)
    for (const Eigen::Vector3d& v : piece)
      outside = std::max(outside, sd(v)), inside = std::min(inside, sd(v));
  EXPECT_LE(outside, outside_max + 1e-9) << "a piece pokes out of the solid";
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
  return g.hulls.size();
}

TEST(ConvexPieces, BoxModelLiesOnItsSurface) {
  const Eigen::Vector3d size(0.04, 0.06, 0.05), h = 0.5 * size;
  const auto sd = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = p.cwiseAbs() - h;
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
  };
  // Sampled every 1.5 mm; probed on another grid (1.1 mm), 0.01 mm under the faces: the
  // flat faces of the pieces lie on the box's faces.
  EXPECT_EQ(expect_faithful(test::box_cloud(size, 0.0015), test::box_cloud(size, 0.0011), 1e-5, sd), 1u)
      << "a convex solid is one piece";
}

TEST(ConvexPieces, CylinderModelLiesOnItsSurface) {
  const double r = 0.033, height = 0.1;
  const auto sd = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d q(p.head<2>().norm() - r, std::abs(p.z()) - 0.5 * height);
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
  };
  // Between rings 1.5 mm apart the chords of the side lie (1.5 mm)^2 / (8 r) = 0.009 mm inside
  // the circle: probes 0.02 mm under the surface are inside the model.
  EXPECT_EQ(expect_faithful(test::cylinder_cloud(r, height, 0.0015), test::cylinder_cloud(r, height, 0.0011),
                            2e-5, sd),
            1u);
}

TEST(ConvexPieces, PiecesOfAThinWallStayInsideIt) {
  // A plate 4 mm thick: the points are copied half the wall (2 mm) inward from each face, not
  // the 3 cm of kThickness, so no piece pokes out of the other face.
  const Eigen::Vector3d size(0.004, 0.06, 0.05), h = 0.5 * size;
  const auto sd = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = p.cwiseAbs() - h;
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
  };
  expect_faithful(test::box_cloud(size, 0.0015), test::box_cloud(size, 0.0011), 1e-5, sd);
  // A one-sided scan of the plate (its +x face only) gets the 3 cm of volume behind it.
  Cloud face = test::box_cloud(size, 0.0015);
  Cloud front;
  for (std::size_t i = 0; i < face.points.size(); ++i)
    if (face.normals[i].x() > 0.5)
      front.points.push_back(face.points[i]), front.normals.push_back(face.normals[i]);
  const ObjectGeometry g = convex_pieces_from_points(front.points, front.normals, kConcavity, kThickness);
  ASSERT_EQ(g.hulls.size(), 1u);
  double deepest = 0;
  for (const Eigen::Vector3d& v : g.hulls[0]) deepest = std::min(deepest, v.x() - h.x());
  EXPECT_NEAR(deepest, -kThickness, 1e-9);
}

TEST(ConvexPieces, AnLShapedSolidIsSplitAndItsNotchStaysOpen) {
  // Two 6 x 2 x 2 cm bars overlapping in a 2 x 2 x 2 cm corner: the hull of the whole would fill
  // the 4 x 4 cm notch (2.8 cm deep); the pieces reach at most kConcavity into it.
  const Eigen::Vector3d a_size(0.06, 0.02, 0.02), b_size(0.02, 0.06, 0.02);
  const Eigen::Vector3d a_center(0.03, 0.01, 0.01), b_center(0.01, 0.03, 0.01);
  const auto box_sd = [](const Eigen::Vector3d& p, const Eigen::Vector3d& c, const Eigen::Vector3d& size) {
    const Eigen::Vector3d q = (p - c).cwiseAbs() - 0.5 * size;
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
  };
  const auto sd = [&](const Eigen::Vector3d& p) {
    return std::min(box_sd(p, a_center, a_size), box_sd(p, b_center, b_size));
  };
  const auto l_cloud = [&](double step) {
    Cloud out;
    for (const auto& [size, center] : {std::pair{a_size, a_center}, std::pair{b_size, b_center}}) {
      const Cloud c = test::box_cloud(size, step, center);
      for (std::size_t i = 0; i < c.points.size(); ++i)
        if (sd(c.points[i]) > -1e-9) out.points.push_back(c.points[i]), out.normals.push_back(c.normals[i]);
    }
    return out;
  };
  EXPECT_GT(expect_faithful(l_cloud(0.0015), l_cloud(0.0011), 1e-5, sd, kConcavity), 1u);
}

TEST(ConvexPieces, PiecesAreFew) {
  const Cloud box = test::box_cloud({0.04, 0.06, 0.05}, 0.0015);
  const ObjectGeometry g = convex_pieces_from_points(box.points, box.normals, kConcavity, kThickness);
  EXPECT_EQ(g.hulls.size(), 1u);
  EXPECT_EQ(g.hulls[0].size(), 8u) << "the box's hull: its 8 corners";
  EXPECT_NE(g.source.find("1 convex pieces"), std::string::npos) << g.source;
  const Cloud cylinder = test::cylinder_cloud(0.033, 0.1, 0.0015);
  EXPECT_EQ(
      convex_pieces_from_points(cylinder.points, cylinder.normals, kConcavity, kThickness, 1).hulls.size(),
      1u);
}

TEST(ConvexPieces, BadInputIsNamed) {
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
      message([&] { convex_pieces_from_points(box.points, box.normals, 0, kThickness); }).find("concavity"),
      std::string::npos);
  EXPECT_NE(
      message([&] { convex_pieces_from_points(box.points, box.normals, kConcavity, -1); }).find("depth"),
      std::string::npos);
  EXPECT_NE(message([&] { convex_pieces_from_points({}, {}, kConcavity, kThickness); }).find("no points"),
            std::string::npos);
  std::vector<Eigen::Vector3d> normals = box.normals;
  normals[3] = Eigen::Vector3d::Zero();
  EXPECT_NE(message([&] {
              convex_pieces_from_points(box.points, normals, kConcavity, kThickness);
            }).find("normal 3 is not a unit vector"),
            std::string::npos);
  normals.pop_back();
  EXPECT_NE(message([&] {
              convex_pieces_from_points(box.points, normals, kConcavity, kThickness);
            }).find("normals for"),
            std::string::npos);
}

}  // namespace
}  // namespace graspmap
