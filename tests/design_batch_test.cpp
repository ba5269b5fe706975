// The design batch (docs/design.md): content-hash cache, resume, failures that do not stop the
// batch, the summary files; and the metrics on maps whose values are known.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "design_files.hpp"
#include "graspmap/design.hpp"
#include "graspmap/error.hpp"
#include "graspmap/map_io.hpp"
#include "graspmap/so3_grid.hpp"

namespace graspmap::test {
namespace {

namespace fs = std::filesystem;
using Status = DesignJobResult::Status;

DesignStudy small_study(const TempDir& dir) {
  DesignLoadOptions o;
  o.gripper_dir = source_gripper_dir();
  return load_design(write_design_file(dir), o);
}

TEST(DesignBatch, ASecondRunComputesNothingAndGivesTheSameMetrics) {
  TempDir dir;
  const DesignStudy study = small_study(dir);
  const std::string out = dir.file("out");
  const DesignRun first = run_design(study, out);
  ASSERT_EQ(first.jobs.size(), 4u);
  EXPECT_EQ(first.computed, 4);
  EXPECT_EQ(first.failed, 0) << first.jobs[0].error;
  for (const DesignJobResult& r : first.jobs) {
    EXPECT_TRUE(fs::is_regular_file(fs::path(out) / r.job.map_file));
    EXPECT_GT(r.metrics.cells_graspable, 0);
  }
  const DesignRun second = run_design(study, out);
  EXPECT_EQ(second.computed, 0);
  EXPECT_EQ(second.reused, 4);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(second.jobs[i].metrics.good_cells, first.jobs[i].metrics.good_cells);
    EXPECT_EQ(second.jobs[i].metrics.approach_coverage, first.jobs[i].metrics.approach_coverage);
    EXPECT_EQ(second.jobs[i].metrics.epsilon_top, first.jobs[i].metrics.epsilon_top);
  }
  // Only maps and no temporaries in maps/.
  for (const std::string& name : TempDir::entries_of(fs::path(out) / "maps"))
    EXPECT_EQ(fs::path(name).extension(), ".h5") << name;
}

TEST(DesignBatch, ResumesAfterAMissingOrPartialMap) {
  TempDir dir;
  const DesignStudy study = small_study(dir);
  const std::string out = dir.file("out");
  const DesignRun first = run_design(study, out);
  ASSERT_EQ(first.computed, 4);
  fs::remove(fs::path(out) / first.jobs[1].job.map_file);  // killed before it was written
  const std::string partial = (fs::path(out) / first.jobs[2].job.map_file).string();
  fs::resize_file(partial, fs::file_size(partial) / 2);  // a partial file (not one written atomically)
  const DesignRun second = run_design(study, out);
  EXPECT_EQ(second.computed, 2);
  EXPECT_EQ(second.reused, 2);
  EXPECT_EQ(second.jobs[1].status, Status::Computed);
  EXPECT_EQ(second.jobs[2].status, Status::Computed);
  EXPECT_EQ(second.jobs[2].metrics.good_cells, first.jobs[2].metrics.good_cells);
  EXPECT_NO_THROW(read_map(partial));
}

TEST(DesignBatch, RanksSplitTheJobsAndShareTheCache) {
  TempDir dir;
  const DesignStudy study = small_study(dir);
  const std::string out = dir.file("out");
  DesignRunOptions rank1;
  rank1.rank = 1;
  rank1.ranks = 2;
  const DesignRun part = run_design(study, out, rank1);
  ASSERT_EQ(part.jobs.size(), 2u);
  EXPECT_EQ(part.jobs[0].job.key, design_jobs(study)[1].key);
  const DesignRun all = run_design(study, out);
  EXPECT_EQ(all.computed, 2);
  EXPECT_EQ(all.reused, 2);
  rank1.rank = 2;
  EXPECT_THROW(run_design(study, out, rank1), Error);
}

TEST(DesignBatch, NextJobHandsOutTheJobsInsteadOfTheRanks) {
  TempDir dir;
  const DesignStudy study = small_study(dir);
  const std::string out = dir.file("out");
  std::vector<std::size_t> handed{0, 3};  // what a shared counter gave this process
  std::vector<std::pair<std::int64_t, std::int64_t>> reports;
  DesignRunOptions options;
  options.rank = 1;  // ignored with next_job
  options.ranks = 2;
  std::size_t at = 0;  // the next entry of `handed`
  options.next_job = [&]() -> std::optional<std::size_t> {
    if (at == handed.size()) return std::nullopt;
    return handed[at++];
  };
  options.progress = [&](ProgressStage, std::int64_t done, std::int64_t total) {
    reports.emplace_back(done, total);
    return true;
  };
  const DesignRun part = run_design(study, out, options);
  ASSERT_EQ(part.jobs.size(), 2u);
  EXPECT_EQ(part.computed, 2);
  EXPECT_EQ(part.jobs[0].job.key, design_jobs(study)[0].key);
  EXPECT_EQ(part.jobs[1].job.key, design_jobs(study)[3].key);
  // Progress of this process's maps over every job of the batch.
  const std::vector<std::pair<std::int64_t, std::int64_t>> expected{{0, 4}, {1, 4}, {2, 4}};
  EXPECT_EQ(reports, expected);
  EXPECT_EQ(run_design(study, out).computed, 2);  // the other two

  handed = {4};  // past the last job
  at = 0;
  EXPECT_THROW(run_design(study, out, options), Error);
}

TEST(DesignBatch, KeysFollowTheContentNotTheThreads) {
  TempDir dir;
  DesignStudy study = small_study(dir);
  const std::string key = design_job_key(study, 0, 0);
  EXPECT_EQ(key.size(), 16u);
  EXPECT_NE(key, design_job_key(study, 1, 0));  // another aperture
  EXPECT_NE(key, design_job_key(study, 0, 1));  // another object
  study.map.threads = 7;
  EXPECT_EQ(key, design_job_key(study, 0, 0));
  study.map.resolution = 0.011;
  EXPECT_NE(key, design_job_key(study, 0, 0));
  study.map.resolution = 0.012;
  study.objects[0].mass = 0.5;
  EXPECT_NE(key, design_job_key(study, 0, 0));
  study.objects[0].mass.reset();
  study.objects[0].file_hash = "0000000000000000";  // the file's content changed
  EXPECT_NE(key, design_job_key(study, 0, 0));
}

TEST(DesignBatch, AnObjectThatFailsIsReportedAndTheBatchGoesOn) {
  TempDir dir;
  DesignStudy study = small_study(dir);
  // Corrupt the box after the study was loaded (it passed the existence check).
  std::ofstream(study.objects[0].path) << "1 2 three\n";
  const std::string out = dir.file("out");
  const DesignRun run = run_design(study, out);
  EXPECT_EQ(run.failed, 2);
  EXPECT_EQ(run.computed, 2);
  EXPECT_EQ(run.jobs[0].status, Status::Failed);
  EXPECT_NE(run.jobs[0].error.find("box.xyz"), std::string::npos) << run.jobs[0].error;
  EXPECT_EQ(run.jobs[0].error.find('\n'), std::string::npos);
  write_design_summary(study, run, out);
  const std::string csv = slurp(out + "/summary.csv");
  const std::string json = slurp(out + "/summary.json");
  EXPECT_NE(csv.find(",failed,"), std::string::npos) << csv;
  EXPECT_NE(json.find("\"failed\": 2"), std::string::npos) << json;
  EXPECT_NE(json.find("\"objects_failed\": 1"), std::string::npos) << json;
  // Header + 2 designs x (2 objects + 1 aggregate row).
  EXPECT_EQ(lines(csv), 1 + 2 * 3);
  EXPECT_EQ(csv.rfind("scope,design,object,status,max_aperture,objects,", 0), 0u) << csv;
}

// ---------------------------------------------------------------------------------------------
// Metrics on hand-made maps

/// A 5 x 5 x 5 voxel grid with 72 orientations.
GraspMap grid_map() {
  GraspMap m;
  m.grid.dims = Eigen::Vector3i(5, 5, 5);
  m.grid.resolution = 0.01;
  m.grid.orientation_count = 72;
  return m;
}

void add_cell(GraspMap& m, const Eigen::Vector3i& voxel, int orientation, double grade,
              double epsilon = 0.1) {
  static const std::vector<Eigen::Quaterniond> rotations = orientation_grid(72);
  MapCell c;
  c.cell_id = m.grid.cell_id(m.grid.voxel_index(voxel), orientation);
  c.rotation = rotations[std::size_t(orientation)];
  c.measures.fill(0);
  c.measures[kGrade] = grade;
  c.measures[kEpsilonL1] = epsilon;
  m.cells.push_back(c);
  std::sort(m.cells.begin(), m.cells.end(),
            [](const MapCell& a, const MapCell& b) { return a.cell_id < b.cell_id; });
}

TEST(DesignMetrics, OneApproachDirectionCoversOneBinsSolidAngle) {
  GraspMap m = grid_map();
  for (int x = 0; x < 5; ++x) add_cell(m, {x, 2, 2}, 5, 0.9);  // one orientation: one approach axis
  add_cell(m, {0, 0, 0}, 9, 0.1);                              // not good: ignored
  DesignMetricParams p;
  p.grade = 0.5;
  const MapMetrics r = map_metrics(m, p);
  EXPECT_EQ(r.good_cells, 5);
  EXPECT_DOUBLE_EQ(r.approach_coverage, 1.0 / (p.approach_bands * p.approach_sectors));
  EXPECT_DOUBLE_EQ(r.best_grade, 0.9);
}

TEST(DesignMetrics, ApproachBinsHaveEqualSolidAngles) {
  // Bands of equal height in z have equal areas (Archimedes); directions spread evenly on the
  // sphere fill the bins evenly.
  const int bands = 4, sectors = 8, n = 32000;
  std::vector<int> count(bands * sectors, 0);
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1 - z * z);
    ++count[std::size_t(
        approach_bin({r * std::cos(golden * i), r * std::sin(golden * i), z}, bands, sectors))];
  }
  for (const int c : count) EXPECT_NEAR(c, n / (bands * sectors), 0.02 * n / (bands * sectors));
  EXPECT_EQ(approach_bin({0, 0, 1}, bands, sectors) / sectors, bands - 1);
  EXPECT_EQ(approach_bin({0, 0, -1}, bands, sectors) / sectors, 0);
}

TEST(DesignMetrics, PoseToleranceCountsGoodGridNeighbours) {
  DesignMetricParams p;
  p.grade = 0.5;
  p.orientation_neighbours = 6;
  GraspMap isolated = grid_map();
  add_cell(isolated, {2, 2, 2}, 0, 0.9);
  add_cell(isolated, {2, 2, 3}, 0, 0.2);  // a neighbour, but not good
  EXPECT_EQ(map_metrics(isolated, p).pose_tolerance, 0.0);

  // Two good cells side by side inside the grid: each has 1 good of 6 voxel + 6 orientation
  // neighbours.
  GraspMap pair = grid_map();
  add_cell(pair, {2, 2, 2}, 0, 0.9);
  add_cell(pair, {3, 2, 2}, 0, 0.9);
  EXPECT_DOUBLE_EQ(map_metrics(pair, p).pose_tolerance, 1.0 / 12);

  // Voxel neighbours only: a centre whose 6 neighbours are good (share 1), each of them with one
  // good neighbour of 6 (1/6): mean (1 + 6/6) / 7.
  p.orientation_neighbours = 0;
  GraspMap star = grid_map();
  add_cell(star, {2, 2, 2}, 0, 0.9);
  for (int axis = 0; axis < 3; ++axis)
    for (int s = -1; s <= 1; s += 2) {
      Eigen::Vector3i v(2, 2, 2);
      v[axis] += s;
      add_cell(star, v, 0, 0.9);
    }
  EXPECT_DOUBLE_EQ(map_metrics(star, p).pose_tolerance, 2.0 / 7);
  // At the grid's corner only the neighbours inside the grid count: 1 of 3, and 1 of 4.
  GraspMap corner = grid_map();
  add_cell(corner, {0, 0, 0}, 0, 0.9);
  add_cell(corner, {1, 0, 0}, 0, 0.9);
  EXPECT_DOUBLE_EQ(map_metrics(corner, p).pose_tolerance, (1.0 / 3 + 1.0 / 4) / 2);
  p.grade = 0.95;  // no good cell: undefined
  EXPECT_TRUE(std::isnan(map_metrics(corner, p).pose_tolerance));
}

TEST(DesignMetrics, OrientationNeighboursAreTheNearestOthers) {
  const auto rotations = orientation_grid(72);
  const auto near = nearest_orientations(72, 6);
  ASSERT_EQ(near.size(), 72u);
  for (std::size_t i = 0; i < near.size(); ++i) {
    ASSERT_EQ(near[i].size(), 6u);
    double farthest = 0;
    for (const int j : near[i]) {
      EXPECT_NE(std::size_t(j), i);
      farthest = std::max(farthest, rotations[i].angularDistance(rotations[std::size_t(j)]));
    }
    for (std::size_t j = 0; j < rotations.size(); ++j) {  // nothing outside the list is nearer
      if (j != i && std::find(near[i].begin(), near[i].end(), int(j)) == near[i].end()) {
        EXPECT_GE(rotations[i].angularDistance(rotations[j]), farthest - 1e-12);
      }
    }
  }
}

TEST(DesignMetrics, SharesEpsilonAndCoverage) {
  GraspMap m = grid_map();
  m.counts.cells_collision_free = 40;
  m.counts.cells_graspable = 10;
  add_cell(m, {1, 1, 1}, 0, 0.9, 0.2);
  add_cell(m, {1, 1, 2}, 0, 0.8, 0.1);
  add_cell(m, {1, 1, 3}, 0, 0.7, std::nan(""));  // epsilon not computed: left out
  add_cell(m, {1, 1, 4}, 0, 0.6, 0.9);
  DesignMetricParams p;
  p.grade = 0.75;
  p.k = 2;
  p.top = 3;
  const MapMetrics r = map_metrics(m, p);
  EXPECT_DOUBLE_EQ(r.graspable_share, 0.25);
  EXPECT_EQ(r.good_cells, 2);
  EXPECT_TRUE(r.covered);
  EXPECT_DOUBLE_EQ(r.epsilon_top, 0.15);  // the 3 best: 0.2, 0.1, NaN
  MapMetrics uncovered = r;
  uncovered.covered = false;
  uncovered.pose_tolerance = std::nan("");
  const DesignAggregate a = aggregate_metrics({r, uncovered}, 1);
  EXPECT_EQ(a.objects, 2);
  EXPECT_EQ(a.objects_failed, 1);
  EXPECT_DOUBLE_EQ(a.object_coverage, 0.5);
  EXPECT_DOUBLE_EQ(a.pose_tolerance, r.pose_tolerance);  // NaN left out
  EXPECT_THROW(map_metrics(m, DesignMetricParams{.grade = 2}), Error);
}

}  // namespace
}  // namespace graspmap::test
