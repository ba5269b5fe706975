// Issue 14, items 4-6: NaN and out-of-range parameters refused with the parameter named;
// degenerate and mis-scaled clouds refused or warned with the reason; truncated STL and PCD data
// beyond POINTS refused; a viewpoint inside the cloud's hull ignored; progress and cancellation
// of normal estimation. The crafted inputs are made here.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "analytic_shapes.hpp"
#include "graspmap/cloud_io.hpp"
#include "graspmap/map_builder.hpp"
#include "graspmap/object_input.hpp"
#include "graspmap/physics.hpp"
#include "graspmap/preprocess.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

using test::kInf;
using test::kNaN;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

template <class Params>
struct Setter {
  const char* name;  ///< "Struct::field", as the error names it
  std::function<void(Params&, double)> set;
  std::vector<double> bad;  ///< NaN is always tried too
};

const ObjectModel& small_sphere() {
  static const ObjectModel model(test::sphere_cloud(0.03, 600));
  return model;
}

// The issue's cases end to end through build_map (every field's table: tests/map_params_test.cpp).
TEST(HardeningParams, TheIssuesNaNParametersAreRefusedByBuildMap) {
  using P = MapParams;
  const std::vector<Setter<P>> fields = {
      {"MeasureParams::friction", [](P& p, double v) { p.measures.friction = v; }, {-0.1, 1e300, kInf}},
      {"SurfaceScanParams::normal_cone", [](P& p, double v) { p.surface.normal_cone = v; }, {-0.1, 2, kInf}},
      {"SurfaceScanParams::sample_spacing",
       [](P& p, double v) { p.surface.sample_spacing = v; },
       {-1, 1e300, kInf}},
      {"SurfaceScanParams::margin_factor",
       [](P& p, double v) { p.surface.margin_factor = v; },
       {-1, 1e300, kInf}},
  };
  const GripperModel gripper = test::parallel_gripper();
  for (const auto& f : fields) {
    std::vector<double> values = f.bad;
    values.push_back(kNaN);
    for (double v : values) {
      MapParams p;
      p.resolution = 0.01;
      p.orientations = 72;
      f.set(p, v);
      SCOPED_TRACE(std::string(f.name) + " = " + std::to_string(v));
      EXPECT_GRASPMAP_ERROR(build_map(small_sphere(), gripper, p), f.name, "must be");
      if (std::string(f.name).rfind("SurfaceScanParams", 0) == 0) {  // the scan checks its own too
        const CellEvaluator evaluator(small_sphere(), gripper, map_grid(small_sphere(), gripper, MapParams{}),
                                      MapParams{});
        EXPECT_GRASPMAP_ERROR(surface_scan_cells(evaluator, p.surface, 1), f.name);
      }
    }
  }
}

TEST(HardeningParams, EveryFloatingObjectInputParameterRefusesNaN) {
  using P = ObjectInputParams;
  const std::vector<Setter<P>> fields = {
      {"ObjectInputParams::downsample", [](P& p, double v) { p.downsample = v; }, {-1, kInf}},
      {"SamplingParams::spacing", [](P& p, double v) { p.sampling.spacing = v; }, {-1, kInf}},
      {"SegmentParams::plane_distance", [](P& p, double v) { p.segmentation.plane_distance = v; }, {0, kInf}},
      {"SegmentParams::cluster_distance",
       [](P& p, double v) { p.segmentation.cluster_distance = v; },
       {0, kInf}},
      {"ObjectParams::min_extent", [](P& p, double v) { p.object.min_extent = v; }, {-1, kInf}},
      {"ObjectParams::max_extent", [](P& p, double v) { p.object.max_extent = v; }, {0}},
      {"ObjectParams::flat_ratio", [](P& p, double v) { p.object.flat_ratio = v; }, {-1, 1}},
      {"ObjectParams::max_float32_step", [](P& p, double v) { p.object.max_float32_step = v; }, {0, -1}},
      {"ObjectInputParams::viewpoint",
       [](P& p, double v) { p.viewpoint = Eigen::Vector3d(v, 0, 0); },
       {kInf}},
  };
  for (const auto& f : fields) {
    std::vector<double> values = f.bad;
    values.push_back(kNaN);
    for (double v : values) {
      ObjectInputParams p;
      f.set(p, v);
      SCOPED_TRACE(std::string(f.name) + " = " + std::to_string(v));
      EXPECT_GRASPMAP_ERROR(prepare_object(test::sphere_cloud(0.03, 600), p), f.name);
    }
  }
  ObjectInputParams p;
  p.sampling.point_count = 0;
  EXPECT_GRASPMAP_ERROR(check(p), "SamplingParams::point_count");
}

TEST(HardeningParams, ADriveOfNaNIsNotReplacedByTheGrippers) {
  const GripperModel gripper = test::parallel_gripper();
  for (double v : {kNaN, -1.0}) {
    PhysicsParams p;
    p.finger_force = v;
    EXPECT_GRASPMAP_ERROR(check(resolve_drive(p, gripper)), "PhysicsParams::finger_force");
    p = PhysicsParams{};
    p.close_speed = v;
    EXPECT_GRASPMAP_ERROR(check(resolve_drive(p, gripper)), "PhysicsParams::close_speed");
  }
  PhysicsParams p;  // 0 still means the gripper's (or the default)
  EXPECT_GT(resolve_drive(p, gripper).finger_force, 0);
}

// ---------------------------------------------------------------------------------------------
// Degenerate and mis-scaled clouds

Cloud points_cloud(std::vector<Eigen::Vector3d> pts, const std::string& source = "c.xyz") {
  Cloud c;
  c.points = std::move(pts);
  c.normals.assign(c.points.size(), Eigen::Vector3d::UnitZ());
  c.source = source;
  return c;
}

TEST(HardeningClouds, IdenticalAndCollinearPointsAreRefused) {
  EXPECT_GRASPMAP_ERROR(ObjectModel(points_cloud(std::vector<Eigen::Vector3d>(2000, {0.1, 0.2, 0.3}))),
                        "c.xyz: ", "all 2000 points are the same point");
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 2000; ++i) line.emplace_back(0.00005 * i, 0.0001 * i, 0.05);
  EXPECT_GRASPMAP_ERROR(ObjectModel(points_cloud(line)), "c.xyz: ", "on a line", "covariance rank 1");
  // Noise far below the length does not make it graspable.
  for (std::size_t i = 0; i < line.size(); ++i) line[i].z() += (i % 2 ? 1e-6 : -1e-6);
  EXPECT_GRASPMAP_ERROR(ObjectModel(points_cloud(line)), "on a line");
  // prepare_object refuses them before estimating normals.
  Cloud bare = points_cloud(std::vector<Eigen::Vector3d>(2000, {0.1, 0.2, 0.3}));
  bare.normals.clear();
  EXPECT_GRASPMAP_ERROR(prepare_object(bare, {}), "c.xyz: ", "same point");
}

TEST(HardeningClouds, ACoplanarCloudWarnsUnlessASingleView) {
  std::vector<Eigen::Vector3d> plane;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) plane.emplace_back(0.0025 * i, 0.0025 * j, 0.0);
  const ObjectModel flat(points_cloud(plane, "plate.xyz"));
  ASSERT_EQ(flat.warnings().size(), 1u);
  EXPECT_TRUE(contains(flat.warnings()[0], "plate.xyz: the points lie in a plane")) << flat.warnings()[0];
  EXPECT_TRUE(contains(flat.warnings()[0], "map is likely empty"));
  // Its map is empty, and the warning is why; build_map itself succeeds.
  MapParams p;
  p.resolution = 0.01;
  p.orientations = 72;
  EXPECT_TRUE(build_map(flat, test::parallel_gripper(), p).cells.empty());
  // A face seen by a sensor (viewpoint in front of it) is a legitimate single view: no warning.
  Cloud view = points_cloud(plane, "face.pcd");
  view.viewpoint = Eigen::Vector3d(0.05, 0.05, 0.5);
  EXPECT_TRUE(ObjectModel(view).warnings().empty());
  // A thin but solid plate (1 mm over 100 mm) is not flat.
  Cloud plate = test::box_cloud({0.1, 0.1, 0.001}, 0.001);
  EXPECT_TRUE(ObjectModel(plate).warnings().empty());
}

TEST(HardeningClouds, AbsurdExtentsGetAUnitsHint) {
  Cloud mm = test::sphere_cloud(0.04, 800);
  for (auto& q : mm.points) q *= 1000;
  mm.source = "mm.xyz";
  EXPECT_GRASPMAP_ERROR(ObjectModel(mm), "mm.xyz: ", "the points span 79.9 m", "ObjectParams::max_extent",
                        "millimetres");
  Cloud km = test::sphere_cloud(0.04, 800);
  for (auto& q : km.points) q /= 1000;
  km.source = "km.xyz";
  EXPECT_GRASPMAP_ERROR(ObjectModel(km), "km.xyz: ", "ObjectParams::min_extent", "kilometres");
  // The thresholds are parameters: off, the same clouds pass.
  ObjectParams off;
  off.max_extent = kInf;
  off.min_extent = 0;
  EXPECT_NO_THROW(ObjectModel(mm, off));
  EXPECT_NO_THROW(ObjectModel(km, off));
}

TEST(HardeningClouds, Float32FarFromTheOriginIsRefusedButFloat64IsNot) {
  const Eigen::Vector3d utm(500000.0, 5000000.0, 100.0);
  Cloud as_float32 = test::sphere_cloud(0.04, 2000);
  Cloud as_float64 = as_float32;
  for (auto& q : as_float32.points) q = (q + utm).cast<float>().cast<double>();
  for (auto& q : as_float64.points) q += utm;
  as_float32.source = "utm.pcd";
  EXPECT_GRASPMAP_ERROR(ObjectModel(as_float32), "utm.pcd: ", "float32", "steps of 0.5 m", "shape is lost");
  // The same place in float64 keeps the shape: a model like the sphere's at the origin.
  const ObjectModel far(as_float64);
  EXPECT_TRUE(far.warnings().empty());
  EXPECT_NEAR(far.radius(), 0.04, 1e-6);
  // float32 near the origin is ordinary.
  Cloud near = test::sphere_cloud(0.04, 2000, {1, 2, 0.5});
  for (auto& q : near.points) q = q.cast<float>().cast<double>();
  EXPECT_NO_THROW(ObjectModel{near});
}

// ---------------------------------------------------------------------------------------------
// Readers

TEST(HardeningReaders, TruncatedAsciiStlIsRefusedWithItsLine) {
  test::TempDir dir;
  const std::string facet =
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
  EXPECT_GRASPMAP_ERROR(read_mesh(dir.write("t.stl", "solid t\n" + facet + facet)), "t.stl: ", "line 15",
                        "truncated", "without 'endsolid'");
  EXPECT_GRASPMAP_ERROR(read_mesh(dir.write("u.stl", "solid t\n" + facet + "facet normal 0 0 1\n")),
                        "u.stl: ", "line 9", "inside a facet");
  // Complete files, one solid or two, still read.
  EXPECT_EQ(read_mesh(dir.write("a.stl", "solid t\n" + facet + "endsolid t\n")).faces.size(), 1u);
  EXPECT_EQ(
      read_mesh(dir.write("b.stl", "solid a\n" + facet + "endsolid a\nsolid b\n" + facet + "endsolid b\n"))
          .faces.size(),
      2u);
}

std::string pcd_header(const std::string& data, int points) {
  return "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + std::to_string(points) +
         "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(points) + "\nDATA " + data + "\n";
}

TEST(HardeningReaders, PcdDataBeyondPointsIsRefused) {
  test::TempDir dir;
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("a.pcd", pcd_header("ascii", 2) + "1 2 3\n4 5 6\n7 8 9\n")),
                        "a.pcd: ", "line 13", "more data than the header's POINTS 2");
  // Blank lines and comments after the data are fine.
  EXPECT_EQ(read_cloud(dir.write("b.pcd", pcd_header("ascii", 2) + "1 2 3\n4 5 6\n\n# end\n")).points.size(),
            2u);
  std::string binary;
  for (int i = 0; i < 3 * 3; ++i) test::append_bytes(binary, float(i));
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("c.pcd", pcd_header("binary", 2) + binary)),
                        "c.pcd: ", "holds at least 3 points", "POINTS 2");
  // A trailing partial point (a newline, padding) is not a point.
  EXPECT_EQ(read_cloud(dir.write("d.pcd", pcd_header("binary", 3) + binary + "\n")).points.size(), 3u);
}

TEST(HardeningReaders, RealPcdFilesStillLoad) {
  const auto dir = test::shared_data() / "clouds";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no shared data at " << dir;
  int n = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.path().extension() == ".pcd") {
      EXPECT_NO_THROW(read_cloud(e.path().string())) << e.path();
      ++n;
    }
  EXPECT_GT(n, 0);
}

// ---------------------------------------------------------------------------------------------
// A viewpoint inside the hull (PCL's default VIEWPOINT 0 0 0 1 0 0 0)

GraspMap small_map(const ObjectModel& object) {
  MapParams p;
  p.resolution = 0.01;
  p.orientations = 72;
  p.threads = 2;
  return build_map(object, test::parallel_gripper(), p);
}

TEST(HardeningViewpoint, AViewpointInsideTheHullIsIgnoredAndSaid) {
  test::TempDir dir;
  Cloud sphere = test::sphere_cloud(0.03, 1500);  // centred at the origin: PCL's default viewpoint inside
  PcdWriteOptions no_normals;
  no_normals.normals = false;
  write_pcd(sphere, dir.file("s.pcd"), no_normals);
  const Cloud read = read_cloud(dir.file("s.pcd"));
  ASSERT_TRUE(read.viewpoint.has_value());
  EXPECT_EQ(*read.viewpoint, Eigen::Vector3d::Zero());
  Cloud without = read;
  without.viewpoint.reset();

  std::vector<std::string> said;
  const ObjectModel with_vp = prepare_object(read, {}, {}, [&](const std::string& w) { said.push_back(w); });
  const ObjectModel no_vp = prepare_object(without, {});
  EXPECT_FALSE(with_vp.viewpoint().has_value());
  EXPECT_TRUE(with_vp.viewpoint_ignored());
  EXPECT_FALSE(no_vp.viewpoint_ignored());
  ASSERT_EQ(said.size(), 1u);
  EXPECT_EQ(said, with_vp.warnings());
  EXPECT_TRUE(contains(said[0], dir.file("s.pcd") + ": the viewpoint (0, 0, 0) lies inside")) << said[0];
  // Outward normals (not toward the centre), the same as without a viewpoint.
  ASSERT_EQ(with_vp.normals().size(), no_vp.normals().size());
  for (std::size_t i = 0; i < with_vp.size(); ++i) {
    EXPECT_EQ(with_vp.normals()[i], no_vp.normals()[i]) << i;
    EXPECT_GT(with_vp.normals()[i].dot(with_vp.points()[i]), 0) << i;
  }
  // The same cells as the cloud without a viewpoint; the map says why it is complete.
  const GraspMap a = small_map(with_vp), b = small_map(no_vp);
  ASSERT_FALSE(b.cells.empty());
  ASSERT_EQ(a.cells.size(), b.cells.size());
  for (std::size_t i = 0; i < a.cells.size(); ++i) {
    EXPECT_EQ(a.cells[i].cell_id, b.cells[i].cell_id);
    EXPECT_EQ(a.cells[i].measures[kGrade], b.cells[i].measures[kGrade]);
  }
  EXPECT_EQ(a.observation, Observation::Complete);
  EXPECT_EQ(a.parameters.at("viewpoint_ignored"), 1.0);
  EXPECT_EQ(b.parameters.count("viewpoint_ignored"), 0u);

  // A viewpoint outside the hull stays: a single view.
  Cloud outside = without;
  outside.viewpoint = Eigen::Vector3d(0.5, 0, 0);
  const ObjectModel view = prepare_object(outside, {});
  EXPECT_TRUE(view.viewpoint().has_value());
  EXPECT_FALSE(view.viewpoint_ignored());
  EXPECT_TRUE(view.warnings().empty());
}

// ---------------------------------------------------------------------------------------------
// Normal estimation: progress, cancellation, the downsampling hint

TEST(HardeningNormals, ReportsProgressIsCancellableAndStaysBitIdentical) {
  Cloud base = test::sphere_cloud(0.05, 20000);
  base.normals.clear();
  Cloud quiet = base;
  tbb::task_arena(1).execute([&] { estimate_normals(quiet, {}); });
  std::int64_t last = 0, total = 0, calls = 0;
  bool monotonic = true;
  Cloud reported = base;
  tbb::task_arena(2).execute([&] {
    estimate_normals(reported, {}, [&](ProgressStage stage, std::int64_t done, std::int64_t all) {
      EXPECT_EQ(stage, ProgressStage::Normals);
      monotonic = monotonic && done >= last;
      last = done;
      total = all;
      ++calls;
      return true;
    });
  });
  EXPECT_GT(calls, 10);
  EXPECT_TRUE(monotonic);
  EXPECT_EQ(last, total);
  EXPECT_EQ(total, 2 * 20000);  // points fitted, then points oriented
  EXPECT_EQ(reported.normals, quiet.normals);

  Cloud cancelled = base;
  EXPECT_THROW(
      estimate_normals(cancelled, {}, [](ProgressStage, std::int64_t, std::int64_t) { return false; }),
      Cancelled);
  EXPECT_TRUE(cancelled.normals.empty());  // left as it was
  EXPECT_THROW(prepare_object(base, {}, [](ProgressStage, std::int64_t, std::int64_t) { return false; }),
               Cancelled);
}

TEST(HardeningNormals, AFarTooDenseCloudGetsADownsamplingHint) {
  // A million points on a 2 cm box: about 0.03 mm apart.
  Cloud dense;
  dense.source = "dense.pcd";
  for (int i = 0; i < 1000000; ++i) {
    const double t = i * 1e-6;
    dense.points.emplace_back(0.02 * std::fmod(t * 997, 1.0), 0.02 * std::fmod(t * 991, 1.0), 0.02 * t);
  }
  std::vector<std::string> said;
  EXPECT_THROW(prepare_object(
                   dense, {}, [](ProgressStage, std::int64_t, std::int64_t) { return false; },
                   [&](const std::string& w) { said.push_back(w); }),
               Cancelled);
  ASSERT_EQ(said.size(), 1u);
  EXPECT_TRUE(contains(said[0], "dense.pcd: 1000000 points about")) << said[0];
  EXPECT_TRUE(contains(said[0], "ObjectInputParams::downsample")) << said[0];
  // A sparser million (a 2 m scene) is not hinted at.
  for (auto& q : dense.points) q *= 100;
  said.clear();
  EXPECT_THROW(prepare_object(
                   dense, {}, [](ProgressStage, std::int64_t, std::int64_t) { return false; },
                   [&](const std::string& w) { said.push_back(w); }),
               Cancelled);
  EXPECT_TRUE(said.empty());
}

}  // namespace
}  // namespace graspmap
