// Sensor simulation: ray-cast depth camera (Embree), noise model, views, organised PCD writing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "graspmap/cloud.hpp"
#include "graspmap/cloud_io.hpp"
#include "graspmap/sensor.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

using test::TempDir;

/// An axis-aligned cube of edge `edge` centred at the origin (12 triangles, outward winding).
Mesh cube(double edge) {
  const double h = edge / 2;
  Mesh m;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back(i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h);
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.faces.emplace_back(q[0], q[1], q[2]);
    m.faces.emplace_back(q[0], q[2], q[3]);
  }
  return m;
}

/// A square of side `side` through the origin whose normal is tilted `tilt` from +z about y.
Mesh tilted_square(double side, double tilt) {
  const Eigen::Vector3d a(std::cos(tilt), 0, -std::sin(tilt)), b(0, 1, 0);
  Mesh m;
  for (int i = 0; i < 4; ++i)
    m.vertices.push_back(side / 2 * ((i & 1 ? 1.0 : -1.0) * a + (i & 2 ? 1.0 : -1.0) * b));
  m.faces = {{0, 1, 3}, {0, 3, 2}};
  return m;
}

SensorNoise no_noise() {
  SensorNoise n;
  n.enabled = false;
  return n;
}

double depth_of(const View& view, const Eigen::Vector3d& p) {
  return (p - view.origin()).dot(view.forward());
}

bool same_bits(const Cloud& a, const Cloud& b) {
  return a.points.size() == b.points.size() &&
         std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(Eigen::Vector3d)) == 0;
}

// The 0.2 m cube seen head-on from +z with its front face (z = 0.1) 1 m away. (A unit cube at
// 1 m would overfill a 640×480 image at fx = 615.)
constexpr double kEdge = 0.2;
const Eigen::Vector3d kEye(0, 0, 1.1);

TEST(SensorScan, CubeHeadOnExactDepthAndFootprint) {
  const CameraIntrinsics cam;
  const View view = look_at(kEye, Eigen::Vector3d::Zero());
  const DepthScan scan = scan_mesh(cube(kEdge), view, cam, no_noise());
  ASSERT_EQ(scan.width, cam.width);
  ASSERT_EQ(scan.height, cam.height);
  ASSERT_EQ(scan.cloud.points.size(), std::size_t(cam.width) * std::size_t(cam.height));
  ASSERT_EQ(scan.cloud.normals.size(), scan.cloud.points.size());
  ASSERT_TRUE(scan.cloud.viewpoint.has_value());
  EXPECT_EQ(*scan.cloud.viewpoint, kEye);

  // The pixel next to the principal point: depth exactly the distance to the face.
  const Eigen::Vector3d& c = scan.cloud.points[240 * 640 + 320];
  ASSERT_TRUE(c.allFinite());
  EXPECT_NEAR(depth_of(view, c), 1.0, 1e-12);
  EXPECT_NEAR(c.z(), kEdge / 2, 1e-12);

  std::size_t hits = 0;
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const std::size_t i = std::size_t(v) * cam.width + u;
      const Eigen::Vector3d& p = scan.cloud.points[i];
      // Where the face projects (with a pixel's margin) there is a return, elsewhere NaN.
      const double x = (u - cam.cx) / cam.fx, y = (v - cam.cy) / cam.fy;
      const double half = kEdge / 2 / 1.0;
      if (std::abs(x) < half - 1.0 / cam.fx && std::abs(y) < half - 1.0 / cam.fy) {
        EXPECT_TRUE(p.allFinite()) << u << "," << v;
      }
      if (std::abs(x) > half + 1.0 / cam.fx || std::abs(y) > half + 1.0 / cam.fy) {
        EXPECT_TRUE(p.array().isNaN().all()) << u << "," << v;
      }
      if (!p.allFinite()) continue;
      ++hits;
      EXPECT_NEAR(p.z(), kEdge / 2, 1e-9);
      EXPECT_LE(std::abs(p.x()), kEdge / 2 + 1e-9);
      EXPECT_LE(std::abs(p.y()), kEdge / 2 + 1e-9);
      EXPECT_NEAR(scan.cloud.normals[i].z(), 1.0, 1e-12);  // facing the camera
    }
  const double area_px = (kEdge * cam.fx) * (kEdge * cam.fy);  // 123 × 123 px
  EXPECT_NEAR(double(hits), area_px, 0.03 * area_px);
  EXPECT_EQ(hits, scan.valid_count());
  EXPECT_EQ(finite_cloud(scan).points.size(), hits);
}

TEST(SensorScan, LookAtConventions) {
  const Eigen::Vector3d eye(0.3, -0.2, 0.5), target(0.01, 0.02, 0.03);
  const View view = look_at(eye, target);
  const Eigen::Matrix3d r = view.world_from_camera.linear();
  EXPECT_TRUE((r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  const Eigen::Vector3d t_cam = view.world_from_camera.inverse() * target;
  EXPECT_NEAR(t_cam.x(), 0, 1e-12);
  EXPECT_NEAR(t_cam.y(), 0, 1e-12);
  EXPECT_NEAR(t_cam.z(), (target - eye).norm(), 1e-12);
  EXPECT_LT(r.col(1).dot(Eigen::Vector3d::UnitZ()), 0);  // world up is image up (−y)
  // Looking straight down the up vector still gives a proper frame.
  const View down = look_at({0, 0, 1}, {0, 0, 0});
  EXPECT_NEAR(down.world_from_camera.linear().determinant(), 1.0, 1e-12);
  EXPECT_TRUE(down.forward().isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_GRASPMAP_ERROR(look_at(eye, eye), "look_at", "coincide");
}

TEST(SensorScan, ViewsOnSphereAreDistinctAndAimed) {
  const Eigen::Vector3d target(0.1, 0.2, 0.3);
  const auto views = views_on_sphere(20, 1.0, target);
  ASSERT_EQ(views.size(), 20u);
  std::vector<Eigen::Vector3d> dirs;
  for (const View& v : views) {
    EXPECT_NEAR((v.origin() - target).norm(), 1.0, 1e-12);
    EXPECT_TRUE(v.forward().isApprox((target - v.origin()).normalized(), 1e-12));
    EXPECT_NEAR(v.world_from_camera.linear().determinant(), 1.0, 1e-12);
    dirs.push_back(v.origin() - target);
  }
  for (std::size_t i = 0; i < dirs.size(); ++i)
    for (std::size_t j = i + 1; j < dirs.size(); ++j)
      EXPECT_GT((dirs[i] - dirs[j]).norm(), 0.3) << i << " " << j;
  // Deterministic.
  const auto again = views_on_sphere(20, 1.0, target);
  for (std::size_t i = 0; i < views.size(); ++i)
    EXPECT_EQ(views[i].world_from_camera.matrix(), again[i].world_from_camera.matrix());
  EXPECT_EQ(views_on_sphere(1, 2.0, target).size(), 1u);
  EXPECT_GRASPMAP_ERROR(views_on_sphere(0, 1.0, target), "views_on_sphere::count: must be >= 1");
  EXPECT_GRASPMAP_ERROR(views_on_sphere(3, 0.0, target),
                        "view_from_direction::distance: must be finite and > 0");
}

TEST(SensorNoiseModel, AxialStdMatchesModel) {
  const CameraIntrinsics cam;
  const View view = look_at(kEye, Eigen::Vector3d::Zero());
  SensorNoise noise;
  noise.disparity_step_px = 0;  // axial noise alone (quantisation checked below)
  const DepthScan clean = scan_mesh(cube(kEdge), view, cam, no_noise());
  const DepthScan noisy = scan_mesh(cube(kEdge), view, cam, noise);
  // Interior pixels (away from the edges, where lateral noise moves the silhouette).
  double sum = 0, sum2 = 0;
  int n = 0, nonzero = 0;
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const double x = (u - cam.cx) / cam.fx, y = (v - cam.cy) / cam.fy;
      if (std::abs(x) > 0.09 || std::abs(y) > 0.09) continue;
      const std::size_t i = std::size_t(v) * cam.width + u;
      ASSERT_TRUE(noisy.cloud.points[i].allFinite());
      const double e = depth_of(view, noisy.cloud.points[i]) - depth_of(view, clean.cloud.points[i]);
      sum += e;
      sum2 += e * e;
      nonzero += std::abs(e) > 0 ? 1 : 0;
      ++n;
      // The point stays on its pixel's ray.
      const Eigen::Vector3d pc = view.world_from_camera.inverse() * noisy.cloud.points[i];
      EXPECT_NEAR(pc.x() / pc.z(), x, 1e-9);
      EXPECT_NEAR(pc.y() / pc.z(), y, 1e-9);
    }
  ASSERT_GT(n, 10000);
  EXPECT_GT(nonzero, n * 9 / 10);
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  const double model = axial_noise_sigma(noise, 1.0, 0.0);
  EXPECT_NEAR(model, 0.0012 + 0.0019 * 0.36, 1e-12);
  EXPECT_NEAR(sd, model, 0.3 * model);
  EXPECT_NEAR(mean, 0.0, 4 * model / std::sqrt(double(n)) + 1e-5);
  // σ_z grows quadratically with depth.
  EXPECT_GT(axial_noise_sigma(noise, 2.0, 0.0), 3 * axial_noise_sigma(noise, 0.8, 0.0));
}

TEST(SensorNoiseModel, DisparityQuantisation) {
  const CameraIntrinsics cam;
  const View view = look_at(kEye, Eigen::Vector3d::Zero());
  SensorNoise noise;
  noise.axial_a = noise.axial_b = noise.axial_angle = 0;
  noise.lateral_px = noise.lateral_angle_px = 0;
  const DepthScan scan = scan_mesh(cube(kEdge), view, cam, noise);
  const double fb = cam.fx * noise.baseline;
  const double step_at_1m = 1.0 * 1.0 * noise.disparity_step_px / fb;  // ≈ 2.7 mm
  EXPECT_NEAR(step_at_1m, 0.00271, 0.00002);
  const double zq = quantise_depth(noise, 1.0, cam.fx);
  EXPECT_LE(std::abs(zq - 1.0), step_at_1m / 2 + 1e-9);
  const double levels = fb / zq / noise.disparity_step_px;
  EXPECT_NEAR(levels, std::round(levels), 1e-9);
  for (const auto& p : scan.cloud.points) {
    if (p.allFinite()) {
      EXPECT_NEAR(depth_of(view, p), zq, 1e-12);
    }
  }
  EXPECT_EQ(quantise_depth(noise, 1.0 + 1e-4, cam.fx), zq);  // same level
  SensorNoise off = noise;
  off.disparity_step_px = 0;
  EXPECT_EQ(quantise_depth(off, 1.2345, cam.fx), 1.2345);
}

TEST(SensorNoiseModel, SeedDeterminism) {
  const CameraIntrinsics cam;
  const View view = look_at(kEye, Eigen::Vector3d::Zero());
  SensorNoise a;
  a.seed = 7;
  SensorNoise b = a;
  b.seed = 8;
  const DepthScan s1 = scan_mesh(cube(kEdge), view, cam, a);
  const DepthScan s2 = scan_mesh(cube(kEdge), view, cam, a);
  const DepthScan s3 = scan_mesh(cube(kEdge), view, cam, b);
  EXPECT_TRUE(same_bits(s1.cloud, s2.cloud));
  EXPECT_FALSE(same_bits(s1.cloud, s3.cloud));
  // Multi-view: view i uses seed + i, so the first view equals the single-view scan.
  ScanOptions opt;
  opt.noise = a;
  const auto many = scan_mesh(cube(kEdge), std::vector<View>{view, view}, opt);
  ASSERT_EQ(many.size(), 2u);
  EXPECT_TRUE(same_bits(many[0].cloud, s1.cloud));
  EXPECT_TRUE(same_bits(many[1].cloud, s3.cloud));
}

TEST(SensorNoiseModel, GrazingAngleDrop) {
  const CameraIntrinsics cam;
  const View view = look_at({0, 0, 1}, Eigen::Vector3d::Zero());
  const Mesh plane = tilted_square(0.4, 85.0 * std::numbers::pi / 180);
  const std::size_t clean = scan_mesh(plane, view, cam, no_noise()).valid_count();
  EXPECT_GT(clean, 2000u);
  const std::size_t noisy = scan_mesh(plane, view, cam, SensorNoise{}).valid_count();
  EXPECT_LE(noisy, clean / 100);
  SensorNoise keep;
  keep.max_incidence = std::numbers::pi / 2;
  EXPECT_GT(scan_mesh(plane, view, cam, keep).valid_count(), clean / 2);
  // A plane tilted 30° is kept.
  EXPECT_GT(
      scan_mesh(tilted_square(0.4, 30.0 * std::numbers::pi / 180), view, cam, SensorNoise{}).valid_count(),
      20000u);
}

TEST(SensorScan, DepthRangeAndErrors) {
  CameraIntrinsics cam;
  const View view = look_at(kEye, Eigen::Vector3d::Zero());
  cam.max_depth = 0.9;  // the face is at 1 m
  EXPECT_EQ(scan_mesh(cube(kEdge), view, cam, no_noise()).valid_count(), 0u);
  cam = {};
  cam.min_depth = 1.1;
  cam.max_depth = 3;
  EXPECT_EQ(scan_mesh(cube(kEdge), view, cam, no_noise()).valid_count(), 0u);

  const SensorNoise off = no_noise();
  EXPECT_GRASPMAP_ERROR(scan_mesh(Mesh{}, view, CameraIntrinsics{}, off), "mesh has no faces");
  Mesh bad = cube(kEdge);
  bad.faces[3][1] = 99;
  EXPECT_GRASPMAP_ERROR(scan_mesh(bad, view, CameraIntrinsics{}, off), "face 3", "99");
  cam = {};
  cam.width = 0;
  EXPECT_GRASPMAP_ERROR(scan_mesh(cube(kEdge), view, cam, off), "CameraIntrinsics::width:", "got 0");
  cam = {};
  cam.fy = -1;
  EXPECT_GRASPMAP_ERROR(scan_mesh(cube(kEdge), view, cam, off), "CameraIntrinsics::fy:");
  // Values that would make ray directions overflow (Embree aborted on them).
  for (auto [field, value] : {std::pair{"cx", -1e300}, {"cy", 1e300}, {"fx", 1e-300}, {"fy", 1e300}}) {
    cam = {};
    (std::string(field) == "cx"   ? cam.cx
     : std::string(field) == "cy" ? cam.cy
     : std::string(field) == "fx" ? cam.fx
                                  : cam.fy) = value;
    const std::string name = std::string("CameraIntrinsics::") + field;
    EXPECT_GRASPMAP_ERROR(scan_mesh(cube(kEdge), view, cam, off), name.c_str(), "px");
  }
  cam = {};
  cam.width = cam.height = 20000;
  EXPECT_GRASPMAP_ERROR(scan_mesh(cube(kEdge), view, cam, off), "CameraIntrinsics::width * height:");
  cam = {};
  cam.max_depth = 0.1;
  EXPECT_GRASPMAP_ERROR(scan_mesh(cube(kEdge), view, cam, off), "CameraIntrinsics::max_depth:");
  SensorNoise noise;
  noise.baseline = 0;
  EXPECT_GRASPMAP_ERROR(scan_mesh(cube(kEdge), view, CameraIntrinsics{}, noise), "SensorNoise::baseline:");
  noise = {};
  noise.max_incidence = 2.0;
  EXPECT_GRASPMAP_ERROR(scan_mesh(cube(kEdge), view, CameraIntrinsics{}, noise),
                        "SensorNoise::max_incidence:");
}

TEST(SensorPcd, OrganisedRoundTripBinaryAndAscii) {
  TempDir dir;
  CameraIntrinsics cam;
  cam.width = 160;
  cam.height = 120;
  cam.fx = cam.fy = 150;
  cam.cx = 79.5;
  cam.cy = 59.5;
  const View view = look_at(kEye, {0.01, 0.02, 0});
  const DepthScan scan = scan_mesh(cube(kEdge), view, cam, SensorNoise{});
  const Cloud finite = finite_cloud(scan);
  ASSERT_GT(finite.points.size(), 100u);
  ASSERT_LT(finite.points.size(), scan.cloud.points.size());  // there are NaNs to skip
  for (const bool binary : {true, false}) {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    const std::string path = dir.file(binary ? "b.pcd" : "a.pcd");
    write_pcd(scan, path, {.binary = binary});
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    EXPECT_NE(s.find("WIDTH 160\nHEIGHT 120\n"), std::string::npos);
    EXPECT_NE(s.find("POINTS 19200\n"), std::string::npos);
    EXPECT_NE(s.find("VIEWPOINT 0 0 1.1 1 0 0 0\n"), std::string::npos);
    EXPECT_NE(s.find("FIELDS x y z normal_x normal_y normal_z\n"), std::string::npos);
    const Cloud back = read_cloud(path);
    ASSERT_EQ(back.points.size(), finite.points.size());
    ASSERT_EQ(back.normals.size(), finite.normals.size());
    for (std::size_t i = 0; i < back.points.size(); ++i) {
      ASSERT_NEAR((back.points[i] - finite.points[i]).norm(), 0.0, 1e-6) << i;
      ASSERT_NEAR((back.normals[i] - finite.normals[i]).norm(), 0.0, 1e-6) << i;
    }
    ASSERT_TRUE(back.viewpoint.has_value());
    EXPECT_EQ(*back.viewpoint, kEye);
  }
  // Unorganised, without normals; no temporaries left behind.
  Cloud plain = finite;
  plain.normals.clear();
  const std::string path = dir.file("u.pcd");
  write_pcd(plain, path);
  const Cloud back = read_cloud(path);
  EXPECT_EQ(back.points.size(), plain.points.size());
  EXPECT_TRUE(back.normals.empty());
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"a.pcd", "b.pcd", "u.pcd"}));
  EXPECT_GRASPMAP_ERROR(write_pcd(plain, 10, 10, dir.file("x.pcd")), "x.pcd", "WIDTH 10 x HEIGHT 10");
  EXPECT_GRASPMAP_ERROR(write_pcd(plain, dir.file("missing/x.pcd")), "missing/x.pcd");
}

/// A side view of the YCB soup can (axis z) from +x at 0.6 m, noise off.
void check_can_side_view(const std::string& mesh_path) {
  const Mesh mesh = read_mesh(mesh_path);
  Eigen::Vector3d lo = mesh.vertices[0], hi = mesh.vertices[0];
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d centre = (lo + hi) / 2;
  const View view = view_from_direction(Eigen::Vector3d::UnitX(), 0.6, centre);
  const DepthScan scan = scan_mesh(mesh, view, CameraIntrinsics{}, no_noise());
  const Cloud cloud = finite_cloud(scan);
  // Projected can: about 0.068 m × 0.102 m at 0.57 m → ~73 × 110 px.
  EXPECT_GT(cloud.points.size(), 5000u);
  EXPECT_LT(cloud.points.size(), 12000u);
  std::size_t far_side = 0;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const Eigen::Vector3d& p = cloud.points[i];
    EXPECT_TRUE((p.array() >= lo.array() - 0.002).all() && (p.array() <= hi.array() + 0.002).all())
        << p.transpose();
    EXPECT_GT(cloud.normals[i].dot(view.origin() - p), 0) << i;  // faces the camera
    far_side += p.x() - centre.x() < -0.002 ? 1 : 0;
  }
  // Only the +x side is seen. The YCB scan is not watertight: a handful of pixels (5 of ~8000
  // in the bundled mesh) look through a small gap near (·, −0.03, 0.03) onto the inside of the
  // far wall, as a real sensor would.
  EXPECT_LE(far_side, cloud.points.size() / 500);
  // With noise: fewer returns (grazing pixels at the silhouette dropped), still near the can.
  const Cloud noisy = finite_cloud(scan_mesh(mesh, view, CameraIntrinsics{}, SensorNoise{}));
  EXPECT_LT(noisy.points.size(), cloud.points.size());
  EXPECT_GT(noisy.points.size(), cloud.points.size() / 2);
}

TEST(SensorScan, YcbSoupCanBundledExample) {
  check_can_side_view(std::string(GRASPMAP_SOURCE_DIR) + "/examples/005_tomato_soup_can.obj");
}

TEST(SensorScan, YcbSoupCanSharedData) {
  const auto path = test::shared_data() / "objects/005_tomato_soup_can/tomato_soup_can_visual.obj";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no real data at " << path;
  check_can_side_view(path.string());
}

}  // namespace
}  // namespace graspmap
