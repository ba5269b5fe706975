// Progress by stage (include/graspmap/progress.hpp): every stage that reports begins at 0, grows,
// ends at its total and carries its own stage; returning false cancels with graspmap::Cancelled
// naming the stage; and reporting changes no result.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "analytic_shapes.hpp"
#include "graspmap/cloud_io.hpp"
#include "graspmap/map_builder.hpp"
#include "graspmap/map_io.hpp"
#include "graspmap/object_input.hpp"
#include "graspmap/preprocess.hpp"
#include "graspmap/queries.hpp"
#include "graspmap/so3_grid.hpp"
#include "map_cells.hpp"
#include "map_samples.hpp"
#include "progress_log.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

using test::ProgressLog;
using test::stop_in;

/// Expects `run` to throw graspmap::Cancelled whose message names `stage`.
template <class Run>
void expect_cancelled(const Run& run, ProgressStage stage) {
  try {
    run();
    ADD_FAILURE() << "not cancelled";
  } catch (const Cancelled& e) {
    EXPECT_EQ(std::string(e.what()), std::string(progress_stage_name(stage)) + " cancelled");
  }
}

TEST(ProgressStages, HaveNamesAndUnits) {
  EXPECT_EQ(progress_stage_name(ProgressStage::Reading), "reading");
  EXPECT_EQ(progress_stage_name(ProgressStage::PhysicsTrials), "physics trials");
  EXPECT_EQ(progress_unit(ProgressStage::Reading), "bytes");
  EXPECT_EQ(progress_unit(ProgressStage::Normals), "points");
  EXPECT_EQ(progress_unit(ProgressStage::Evaluation), "cells");
  EXPECT_EQ(progress_stage_name(ProgressStage::Model), "object model");
  EXPECT_EQ(progress_unit(ProgressStage::Setup), "steps");
  EXPECT_EQ(progress_stage_name(ProgressStage::Batch), "design maps");
  EXPECT_EQ(progress_unit(ProgressStage::Batch), "maps");
  for (ProgressStage s : {ProgressStage::Reading, ProgressStage::Segmentation, ProgressStage::Clustering,
                          ProgressStage::Normals, ProgressStage::Model, ProgressStage::Setup,
                          ProgressStage::Candidates, ProgressStage::Evaluation, ProgressStage::Writing,
                          ProgressStage::PhysicsTrials, ProgressStage::Batch}) {
    EXPECT_NE(progress_stage_name(s), "unknown");
    EXPECT_FALSE(progress_unit(s).empty());
  }
}

// ---------------------------------------------------------------------------------------------
// Readers: bytes parsed of the whole file

constexpr int kPoints = 70000;  // more than the 65536 items between two reports

Cloud many_points() {
  Cloud c = test::sphere_cloud(0.05, kPoints);
  c.source = "";
  return c;
}

std::string text_cloud() {
  std::ostringstream out;
  for (const auto& p : many_points().points) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  return out.str();
}

std::string ply_cloud(bool binary) {
  const Cloud c = many_points();
  std::string out = std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") +
                    " 1.0\nelement vertex " + std::to_string(c.points.size()) +
                    "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  std::ostringstream ascii;
  for (const auto& p : c.points) {
    if (binary)
      for (int a = 0; a < 3; ++a) test::append_bytes(out, float(p[a]));
    else
      ascii << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  }
  return out + ascii.str();
}

/// A strip of n / 2 - 1 triangles over n vertices, as OBJ, OFF or STL (ascii or binary).
std::string strip_mesh(const std::string& format, int n = kPoints) {
  const auto vertex = [](int i) { return Eigen::Vector3d(0.001 * (i / 2), 0.01 * (i % 2), 0.0); };
  std::ostringstream out;
  std::string bytes;
  if (format == "obj") {
    for (int i = 0; i < n; ++i) out << "v " << vertex(i).x() << ' ' << vertex(i).y() << " 0\n";
    for (int i = 0; i + 2 < n; i += 2) out << "f " << i + 1 << ' ' << i + 2 << ' ' << i + 3 << '\n';
  } else if (format == "off") {
    out << "OFF\n" << n << ' ' << (n - 1) / 2 << " 0\n";
    for (int i = 0; i < n; ++i) out << vertex(i).x() << ' ' << vertex(i).y() << " 0\n";
    for (int i = 0; i + 2 < n; i += 2) out << "3 " << i << ' ' << i + 1 << ' ' << i + 2 << '\n';
  } else if (format == "stl") {
    out << "solid strip\n";
    for (int i = 0; i + 2 < n; i += 2) {
      out << "facet normal 0 0 1\nouter loop\n";
      for (int k = 0; k < 3; ++k) out << "vertex " << vertex(i + k).x() << ' ' << vertex(i + k).y() << " 0\n";
      out << "endloop\nendfacet\n";
    }
    out << "endsolid strip\n";
  } else {  // binary stl
    bytes.assign(80, ' ');
    const std::uint32_t triangles = (n - 1) / 2;
    test::append_bytes(bytes, triangles);
    for (int i = 0; i + 2 < n; i += 2) {
      for (float f : {0.f, 0.f, 1.f}) test::append_bytes(bytes, f);
      for (int k = 0; k < 3; ++k)
        for (int a = 0; a < 3; ++a) test::append_bytes(bytes, float(vertex(i + k)[a]));
      test::append_bytes(bytes, std::uint16_t(0));
    }
    return bytes;
  }
  return out.str();
}

struct ReaderCase {
  std::string name;  // file name: its extension picks the reader
  std::string bytes;
  bool mesh = false;
  std::size_t items = kPoints;  // points, or faces of a mesh
};

std::vector<ReaderCase> reader_cases(const test::TempDir& dir) {
  std::vector<ReaderCase> cases;
  for (bool binary : {false, true}) {
    PcdWriteOptions o;
    o.binary = binary;
    const std::string path = dir.file(binary ? "binary.pcd" : "ascii.pcd");
    write_pcd(many_points(), path, o);
    std::ifstream in(path, std::ios::binary);
    cases.push_back({std::filesystem::path(path).filename().string(),
                     std::string(std::istreambuf_iterator<char>(in), {}), false});
  }
  cases.push_back({"cloud.xyz", text_cloud(), false});
  cases.push_back({"cloud.pts", std::to_string(kPoints) + "\n" + text_cloud(), false});
  cases.push_back({"ascii.ply", ply_cloud(false), false});
  cases.push_back({"binary.ply", ply_cloud(true), false});
  const std::size_t faces = kPoints / 2 - 1;
  cases.push_back({"strip.obj", strip_mesh("obj"), true, faces});
  cases.push_back({"strip.off", strip_mesh("off"), true, faces});
  cases.push_back({"ascii.stl", strip_mesh("stl"), true, faces});
  // Binary STL steps once per triangle: enough of them for a report in between.
  cases.push_back({"binary.stl", strip_mesh("binary stl", 3 * kPoints), true, 3 * kPoints / 2 - 1});
  return cases;
}

TEST(ReaderProgress, EveryFormatReportsBytesParsedUpToTheFileSize) {
  test::TempDir dir;
  for (const ReaderCase& c : reader_cases(dir)) {
    SCOPED_TRACE(c.name);
    const std::string path = dir.write("in-" + c.name, c.bytes);
    ProgressLog log;
    std::size_t read = 0;
    if (c.mesh)
      read = read_mesh(path, log.fn()).faces.size();
    else
      read = read_cloud(path, log.fn()).points.size();
    EXPECT_EQ(read, c.items);
    EXPECT_TRUE(log.complete());
    ASSERT_FALSE(log.reports.empty());
    EXPECT_EQ(log.stages(), std::vector<ProgressStage>{ProgressStage::Reading});
    EXPECT_EQ(log.reports.back().total, std::int64_t(c.bytes.size()));
    EXPECT_GE(log.intermediate(ProgressStage::Reading), 1u);     // one every 65536 points or lines
    EXPECT_LE(log.reports.size(), c.bytes.size() / 100000 + 8);  // per block, never per point
  }
}

TEST(ReaderProgress, ReturningFalseCancelsNamingTheStage) {
  test::TempDir dir;
  for (const ReaderCase& c : reader_cases(dir)) {
    SCOPED_TRACE(c.name);
    const std::string path = dir.write("in-" + c.name, c.bytes);
    for (bool at_start : {true, false}) {
      ProgressLog log(stop_in(ProgressStage::Reading, at_start));
      expect_cancelled([&] { c.mesh ? void(read_mesh(path, log.fn())) : void(read_cloud(path, log.fn())); },
                       ProgressStage::Reading);
      ASSERT_FALSE(log.reports.empty());
      EXPECT_LT(log.reports.back().done, log.reports.back().total);  // stopped before the end
    }
  }
}

TEST(ReaderProgress, LoadObjectReportsReadingThenNormals) {
  test::TempDir dir;
  const std::string path = dir.write("cloud.xyz", text_cloud());
  ProgressLog log;
  ObjectInputParams p;
  p.normals.k = 8;
  const ObjectModel reported = load_object(path, p, log.fn());
  EXPECT_TRUE(log.complete());
  EXPECT_EQ(log.stages(), (std::vector<ProgressStage>{ProgressStage::Reading, ProgressStage::Normals,
                                                      ProgressStage::Model}));
  const ObjectModel quiet = load_object(path, p);
  EXPECT_EQ(reported.normals(), quiet.normals());
  EXPECT_EQ(reported.points(), quiet.points());
  EXPECT_EQ(reported.spacing(), quiet.spacing());
  // The object model's steps, cancellable at the start and between steps (a small cloud: the
  // steps after reading do not depend on the report interval).
  std::ostringstream small;
  for (const auto& q : test::sphere_cloud(0.05, 2000).points)
    small << q.x() << ' ' << q.y() << ' ' << q.z() << '\n';
  const std::string small_path = dir.write("small.xyz", small.str());
  for (bool at_start : {true, false}) {
    ProgressLog stopped(stop_in(ProgressStage::Model, at_start));
    expect_cancelled([&] { load_object(small_path, p, stopped.fn()); }, ProgressStage::Model);
  }
}

// ---------------------------------------------------------------------------------------------
// Segmentation: RANSAC iterations, then clustering

Cloud table_scene() {
  Cloud scene;
  for (int i = 0; i < 300; ++i)
    for (int j = 0; j < 300; ++j) scene.points.emplace_back(-0.3 + 0.002 * i, -0.3 + 0.002 * j, 0.0);
  const Cloud box = test::box_cloud({0.04, 0.04, 0.04}, 0.002, {0, 0, 0.03});
  scene.points.insert(scene.points.end(), box.points.begin(), box.points.end());
  return scene;
}

TEST(SegmentationProgress, ReportsIterationsThenClusteringAndChangesNothing) {
  const Cloud scene = table_scene();
  SegmentParams p;
  p.plane_iterations = 200;
  ProgressLog log;
  SupportPlane table_a, table_b;
  const Cloud reported = segment_object(scene, p, &table_a, log.fn());
  EXPECT_TRUE(log.complete());
  EXPECT_EQ(log.stages(),
            (std::vector<ProgressStage>{ProgressStage::Segmentation, ProgressStage::Clustering}));
  EXPECT_GE(log.intermediate(ProgressStage::Segmentation), 3u);  // every 4M point tests
  for (const auto& r : log.reports) {
    if (r.stage == ProgressStage::Segmentation) {
      EXPECT_EQ(r.total, 200);
    }
  }
  const Cloud quiet = segment_object(scene, p, &table_b);
  EXPECT_EQ(reported.points, quiet.points);
  EXPECT_EQ(table_a.normal, table_b.normal);
  EXPECT_EQ(table_a.offset, table_b.offset);
}

TEST(SegmentationProgress, ReturningFalseCancelsEitherPart) {
  const Cloud scene = table_scene();
  SegmentParams p;
  p.plane_iterations = 200;
  for (ProgressStage stage : {ProgressStage::Segmentation, ProgressStage::Clustering}) {
    ProgressLog log(stop_in(stage, true));
    expect_cancelled([&] { segment_object(scene, p, nullptr, log.fn()); }, stage);
    EXPECT_EQ(log.reports.back().stage, stage);
  }
  ObjectInputParams in;
  in.segment = true;
  in.segmentation = p;
  ProgressLog log(stop_in(ProgressStage::Clustering));
  expect_cancelled([&] { prepare_object(scene, in, log.fn()); }, ProgressStage::Clustering);
}

// ---------------------------------------------------------------------------------------------
// Map building: candidates, then evaluation

class BuildProgress : public ::testing::Test {
 protected:
  static MapParams params(ScanMethod method, int threads) {
    return test::coarse_box_map_params(method, threads);
  }
  const ObjectModel object_{test::box_cloud({0.03, 0.04, 0.05}, 0.0025)};
  const GripperModel gripper_ = test::parallel_gripper();
};

TEST_F(BuildProgress, SurfaceScanReportsCandidatesThenEvaluationAndChangesNothing) {
  const GraspMap quiet = build_map(object_, gripper_, params(ScanMethod::Surface, 1));
  ProgressLog log;
  const GraspMap reported = build_map(object_, gripper_, params(ScanMethod::Surface, 2), log.fn());
  EXPECT_TRUE(log.complete());
  EXPECT_EQ(log.stages(), (std::vector<ProgressStage>{ProgressStage::Setup, ProgressStage::Candidates,
                                                      ProgressStage::Evaluation}));
  EXPECT_EQ(log.reports.front().total, 2);  // the set-up's steps: grid, evaluator
  const auto candidates = std::find_if(log.reports.begin(), log.reports.end(),
                                       [](const auto& r) { return r.stage == ProgressStage::Candidates; });
  ASSERT_NE(candidates, log.reports.end());
  EXPECT_EQ(candidates->total, 72);  // orientations
  EXPECT_EQ(log.reports.back().total, reported.counts.cells_evaluated);
  EXPECT_EQ(log.intermediate(ProgressStage::Candidates), 71u);  // one per orientation
  ASSERT_EQ(reported.cells.size(), quiet.cells.size());
  for (std::size_t i = 0; i < quiet.cells.size(); ++i) {
    EXPECT_EQ(reported.cells[i].cell_id, quiet.cells[i].cell_id);
    EXPECT_EQ(std::memcmp(reported.cells[i].measures.data(), quiet.cells[i].measures.data(),
                          sizeof(double) * kMeasureCount),
              0);
  }
}

TEST_F(BuildProgress, VolumeScanReportsEveryCellOfTheGrid) {
  ProgressLog log;
  const GraspMap map = build_map(object_, gripper_, params(ScanMethod::Volume, 2), log.fn());
  EXPECT_TRUE(log.complete());
  EXPECT_EQ(log.stages(), (std::vector<ProgressStage>{ProgressStage::Setup, ProgressStage::Evaluation}));
  EXPECT_EQ(log.reports.back().total, map.grid.cell_count());
  EXPECT_GE(log.intermediate(ProgressStage::Evaluation), 2u);
}

TEST_F(BuildProgress, ReturningFalseCancelsCandidatesOrEvaluation) {
  for (ProgressStage stage : {ProgressStage::Setup, ProgressStage::Candidates, ProgressStage::Evaluation}) {
    for (bool at_start : {true, false}) {
      ProgressLog log(stop_in(stage, at_start));
      expect_cancelled([&] { build_map(object_, gripper_, params(ScanMethod::Surface, 2), log.fn()); },
                       stage);
      // Nothing is reported after the report that cancelled.
      const auto stops = stop_in(stage, at_start);
      for (std::size_t i = 0; i + 1 < log.reports.size(); ++i) EXPECT_FALSE(stops(log.reports[i]));
      EXPECT_EQ(log.reports.back().stage, stage);
      EXPECT_LT(log.reports.back().done, log.reports.back().total);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Writing a map: bytes of cell data, slab by slab

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A map of `cells` plausible cells (two fingers) on a grid large enough.
GraspMap large_map(int cells) {
  GraspMap m = test::sample_map(0, 2);
  m.grid = make_grid(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0.1, 0.1)), 0.005,
                     0.01, 72);
  const std::vector<Eigen::Quaterniond> rots = orientation_grid(72);
  for (int i = 0; i < cells; ++i) m.cells.push_back(test::plausible_cell(m.grid, rots, 3 * std::int64_t(i)));
  m.counts.cells_graspable = cells;
  return m;
}

TEST(WriteProgress, ReportsSlabsUpToTheCellDataAndWritesTheSameMap) {
  test::TempDir dir;
  const GraspMap map = large_map(30000);
  ASSERT_GT(map.cells.size(), 20000u);
  ProgressLog log;
  write_map(map, dir.file("reported.h5"), log.fn());
  EXPECT_TRUE(log.complete());
  EXPECT_EQ(log.stages(), std::vector<ProgressStage>{ProgressStage::Writing});
  EXPECT_GE(log.intermediate(ProgressStage::Writing), 9u);  // at least one per cell dataset
  // Each row's bytes: ids (8 + 8 + 4), position and quaternion (56), measures, fingers, flags.
  const std::int64_t row = 8 + 8 + 4 + 56 + 8 * kMeasureCount + 8 * map.finger_count + 1;
  EXPECT_EQ(log.reports.back().total, row * std::int64_t(map.cells.size()));
  write_map(map, dir.file("quiet.h5"));
  const GraspMap a = read_map(dir.file("reported.h5")), b = read_map(dir.file("quiet.h5"));
  ASSERT_EQ(a.cells.size(), map.cells.size());
  EXPECT_EQ(compare_maps(a, b).shared_identical, true);
}

TEST(WriteProgress, ReturningFalseCancelsAndLeavesTheFileAsItWas) {
  test::TempDir dir;
  const std::string path = dir.file("m.h5");
  write_map(test::sample_map(5), path);
  const std::string before = file_bytes(path);
  for (bool at_start : {true, false}) {
    ProgressLog log(stop_in(ProgressStage::Writing, at_start));
    expect_cancelled([&] { write_map(large_map(30000), path, log.fn()); }, ProgressStage::Writing);
    EXPECT_EQ(file_bytes(path), before);
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"m.h5"});  // no temporary file left
  }
}

}  // namespace
}  // namespace graspmap
