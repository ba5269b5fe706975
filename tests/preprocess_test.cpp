// Downsampling, normal estimation and orientation, scene segmentation.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "graspmap/cloud_io.hpp"
#include "graspmap/preprocess.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

using V3 = Eigen::Vector3d;
const double kGolden = M_PI * (3 - std::sqrt(5.0));

/// Evenly spread points on a sphere (Fibonacci lattice); keep those with z <= zmax.
std::vector<V3> fibonacci_sphere(int n, double r, const V3& centre = V3::Zero(), double zmax = 2) {
  std::vector<V3> pts;
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2 * i + 1.0) / n, s = std::sqrt(1 - z * z), phi = i * kGolden;
    if (z <= zmax) pts.push_back(centre + r * V3(s * std::cos(phi), s * std::sin(phi), z));
  }
  return pts;
}

/// Evenly spread points on an annulus r0 <= |(x,y)| <= r1 in the plane z = 0 (sunflower).
std::vector<V3> sunflower_annulus(int n, double r0, double r1) {
  std::vector<V3> pts;
  for (int i = 0; i < n; ++i) {
    const double r = std::sqrt(r0 * r0 + (r1 * r1 - r0 * r0) * (i + 0.5) / n), phi = i * kGolden;
    pts.emplace_back(r * std::cos(phi), r * std::sin(phi), 0);
  }
  return pts;
}

Cloud cloud_of(std::vector<V3> pts) {
  Cloud c;
  c.points = std::move(pts);
  c.source = "synthetic";
  return c;
}

// ------------------------------------------------------------------------------ downsample

TEST(PreprocessDownsample, KeepsPointNearestEachCubeCentroid) {
  Cloud c = cloud_of({{0.01, 0.01, 0.01},
                      {0.05, 0.05, 0.05},
                      {0.09, 0.09, 0.09},  // cube (0,0,0)
                      {0.15, 0.01, 0.01},  // cube (1,0,0)
                      {0.5, 0.5, 0.5}});   // cube (4,4,4)
  for (std::size_t i = 0; i < c.points.size(); ++i) c.normals.push_back(V3(0, 0, 1) * double(i + 1));
  c.viewpoint = V3(1, 2, 3);
  const Cloud d = downsample(c, 0.1);
  ASSERT_EQ(d.points.size(), 3u);
  EXPECT_EQ(d.points[0], c.points[1]);  // the middle point of the first cube
  EXPECT_EQ(d.points[1], c.points[3]);
  EXPECT_EQ(d.points[2], c.points[4]);
  ASSERT_EQ(d.normals.size(), 3u);
  EXPECT_EQ(d.normals[0], c.normals[1]);
  EXPECT_EQ(d.normals[1], c.normals[3]);
  EXPECT_EQ(d.viewpoint, c.viewpoint);
  EXPECT_EQ(d.source, "synthetic");
}

TEST(PreprocessDownsample, ThinsADenseGridDeterministically) {
  std::vector<V3> grid;
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 50; ++j) grid.emplace_back(i * 0.001, j * 0.001, 0.0);
  const Cloud c = cloud_of(grid);
  const Cloud d = downsample(c, 0.01);
  EXPECT_EQ(d.points.size(), 25u);  // 5 x 5 cubes of 10 x 10 grid points
  const Cloud e = downsample(c, 0.01);
  EXPECT_EQ(d.points, e.points);
  EXPECT_EQ(downsample(c, 0.0).points.size(), c.points.size());  // 0: no downsampling
  EXPECT_GRASPMAP_ERROR(downsample(c, -1.0), "synthetic: ", "spacing");
}

// ------------------------------------------------------------------------------ normals

double fraction_agreeing(const Cloud& c, const std::vector<V3>& expected, double min_dot) {
  std::size_t ok = 0;
  for (std::size_t i = 0; i < c.points.size(); ++i) ok += c.normals[i].dot(expected[i]) > min_dot;
  return double(ok) / double(c.points.size());
}

TEST(PreprocessNormals, SphereNormalsPointOutward) {
  const V3 centre(0.3, -0.2, 0.5);
  Cloud c = cloud_of(fibonacci_sphere(3000, 0.05, centre));
  estimate_normals(c, {});
  ASSERT_EQ(c.normals.size(), c.points.size());
  std::vector<V3> radial;
  for (const auto& p : c.points) radial.push_back((p - centre).normalized());
  for (const auto& n : c.normals) EXPECT_NEAR(n.norm(), 1.0, 1e-9);
  EXPECT_GT(fraction_agreeing(c, radial, 0.99), 0.99);
}

TEST(PreprocessNormals, ThickBowlIsOutwardConsistent) {
  // A bowl: outer hemisphere R (normal radial out), inner hemisphere r (normal toward the
  // centre: into the cavity), flat rim at z = 0 (normal +z). "Away from the centroid"
  // would be wrong on the inner bottom, so this needs orientation propagation.
  const double R = 0.05, r = 0.04;
  std::vector<V3> outer = fibonacci_sphere(14000, R, V3::Zero(), 0.0);
  std::vector<V3> inner = fibonacci_sphere(9000, r, V3::Zero(), 0.0);
  std::vector<V3> rim = sunflower_annulus(1300, r, R);
  std::vector<V3> pts, expected;
  std::vector<bool> away_from_edge;
  const double edge = 0.004;
  for (const auto& p : outer)
    pts.push_back(p), expected.push_back(p.normalized()), away_from_edge.push_back(p.z() < -edge);
  for (const auto& p : inner)
    pts.push_back(p), expected.push_back(-p.normalized()), away_from_edge.push_back(p.z() < -edge);
  for (const auto& p : rim) {
    const double rho = p.head<2>().norm();
    pts.push_back(p), expected.push_back(V3::UnitZ());
    away_from_edge.push_back(rho > r + edge && rho < R - edge);
  }
  Cloud c = cloud_of(pts);
  estimate_normals(c, {});
  std::size_t checked = 0, ok = 0, inner_bottom_up = 0, inner_bottom = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!away_from_edge[i]) continue;
    ++checked;
    ok += c.normals[i].dot(expected[i]) > 0.95;
    if (i >= outer.size() && i < outer.size() + inner.size() && pts[i].z() < -0.038)
      ++inner_bottom, inner_bottom_up += c.normals[i].z() > 0.9;
  }
  EXPECT_GT(double(ok) / double(checked), 0.99) << ok << " of " << checked;
  EXPECT_GT(inner_bottom, 50u);
  EXPECT_EQ(inner_bottom_up, inner_bottom);  // the inside bottom faces up, into the bowl
}

TEST(PreprocessNormals, OrientTowardViewpoint) {
  std::vector<V3> plane;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) plane.emplace_back(i * 0.01, j * 0.01, 0.0);
  Cloud c = cloud_of(plane);
  c.viewpoint = V3(0.1, 0.1, -1);  // the cloud's own viewpoint: below
  estimate_normals(c, {});
  for (const auto& n : c.normals) EXPECT_LT(n.z(), -0.9);
  NormalParams np;
  np.viewpoint = V3(0.1, 0.1, 2);  // an explicit viewpoint wins
  estimate_normals(c, np);
  for (const auto& n : c.normals) EXPECT_GT(n.z(), 0.9);
}

TEST(PreprocessNormals, ErrorsOnTooFewPointsOrBadK) {
  Cloud c = cloud_of({{0, 0, 0}, {1, 0, 0}});
  EXPECT_GRASPMAP_ERROR(estimate_normals(c, {}), "synthetic: ", "at least 3 points", "got 2");
  Cloud d = cloud_of(fibonacci_sphere(100, 1));
  NormalParams np;
  np.k = 2;
  EXPECT_GRASPMAP_ERROR(estimate_normals(d, np), "synthetic: ", "k >= 3");
}

// ------------------------------------------------------------------------------ segmentation

struct Scene {
  Cloud cloud;
  std::size_t box_points = 0, sphere_points = 0;
};

/// A table plane z = 0 (0.4 m square), a box on it (0.06 x 0.04 x 0.1) near the origin and a
/// small sphere (r 0.02) floating at (0.12, 0.12, 0.03).
Scene table_scene() {
  Scene s;
  auto& pts = s.cloud.points;
  for (int i = 0; i <= 80; ++i)
    for (int j = 0; j <= 80; ++j) pts.emplace_back(-0.2 + i * 0.005, -0.2 + j * 0.005, 0.0);
  const V3 lo(-0.03, -0.02, 0.0), hi(0.03, 0.02, 0.1);
  const double step = 0.004;
  const std::size_t before_box = pts.size();
  for (double x = lo.x(); x <= hi.x() + 1e-9; x += step)
    for (double y = lo.y(); y <= hi.y() + 1e-9; y += step)
      for (double z = lo.z(); z <= hi.z() + 1e-9; z += step) {
        const bool surface = x < lo.x() + 1e-9 || x > hi.x() - step + 1e-9 || y < lo.y() + 1e-9 ||
                             y > hi.y() - step + 1e-9 || z > hi.z() - step + 1e-9;
        if (surface && z > 0.006) pts.emplace_back(x, y, z);  // the bottom rests on the table
      }
  s.box_points = pts.size() - before_box;
  const auto ball = fibonacci_sphere(300, 0.02, V3(0.12, 0.12, 0.03));
  pts.insert(pts.end(), ball.begin(), ball.end());
  s.sphere_points = ball.size();
  s.cloud.source = "scene.pcd";
  s.cloud.viewpoint = V3(0, 0, 1);
  return s;
}

TEST(PreprocessSegment, PicksLargestClusterOrTheOneNearPick) {
  const Scene s = table_scene();
  SegmentParams sp;
  const Cloud box = segment_object(s.cloud, sp);
  EXPECT_EQ(box.points.size(), s.box_points);
  for (const auto& p : box.points) ASSERT_TRUE(std::fabs(p.x()) < 0.031 && p.z() > 0.005) << p.transpose();
  EXPECT_EQ(box.viewpoint, s.cloud.viewpoint);
  EXPECT_EQ(box.source, "scene.pcd");
  const Cloud again = segment_object(s.cloud, sp);
  EXPECT_EQ(again.points, box.points);

  sp.pick = V3(0.15, 0.15, 0.05);
  const Cloud ball = segment_object(s.cloud, sp);
  EXPECT_EQ(ball.points.size(), s.sphere_points);
  for (const auto& p : ball.points) ASSERT_LT((p - V3(0.12, 0.12, 0.03)).norm(), 0.0201);

  sp.min_cluster_points = 100000;
  EXPECT_GRASPMAP_ERROR(segment_object(s.cloud, sp), "scene.pcd: ", "no cluster of at least 100000");
}

TEST(PreprocessSegment, KeepsNormalsOfTheChosenCluster) {
  Scene s = table_scene();
  for (std::size_t i = 0; i < s.cloud.points.size(); ++i) s.cloud.normals.push_back(V3(double(i), 0, 0));
  SegmentParams sp;
  sp.pick = V3(0.12, 0.12, 0.03);
  const Cloud ball = segment_object(s.cloud, sp);
  ASSERT_EQ(ball.normals.size(), ball.points.size());
  const std::size_t first = s.cloud.points.size() - s.sphere_points;
  for (std::size_t k = 0; k < ball.points.size(); ++k) {
    const std::size_t i = std::size_t(ball.normals[k].x());
    EXPECT_EQ(i, first + k);
    EXPECT_EQ(ball.points[k], s.cloud.points[i]);
  }
}

// ------------------------------------------------------------------------------ real data

V3 extent_of(const std::vector<V3>& pts) {
  V3 lo = pts[0], hi = pts[0];
  for (const auto& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return hi - lo;
}

TEST(PreprocessRealData, SegmentsTheMilkCartonOutOfTheClutteredScene) {
  const auto file = test::shared_data() / "clouds/pcl/milk_cartoon_all_small_clorox.pcd";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "real data file " << file << " is absent";
  const Cloud scene = downsample(read_cloud(file.string()), 0.003);
  Cloud milk = segment_object(scene, {});
  // milk.pcd is the carton cut out of this scene: extent 0.1539 x 0.2521 x 0.177 (manifest).
  const V3 e = extent_of(milk.points);
  EXPECT_NEAR(e.x(), 0.1539, 0.01);
  EXPECT_NEAR(e.y(), 0.2521, 0.01);
  EXPECT_NEAR(e.z(), 0.177, 0.01);
  ASSERT_TRUE(milk.viewpoint.has_value());
  estimate_normals(milk, {});
  std::size_t facing = 0;  // oriented toward the sensor
  for (std::size_t i = 0; i < milk.points.size(); ++i)
    facing += milk.normals[i].dot(*milk.viewpoint - milk.points[i]) > 0;
  EXPECT_EQ(facing, milk.points.size());
}

TEST(PreprocessRealData, SegmentsTheGpdMug) {
  const auto file = test::shared_data() / "clouds/gpd/table_mug.pcd";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "real data file " << file << " is absent";
  const Cloud mug = segment_object(downsample(read_cloud(file.string()), 0.003), {});
  const V3 e = extent_of(mug.points);
  EXPECT_GT(mug.points.size(), 500u);
  EXPECT_GT(e.minCoeff(), 0.05);  // mug-sized, not the table
  EXPECT_LT(e.maxCoeff(), 0.16);
}

}  // namespace
}  // namespace graspmap
