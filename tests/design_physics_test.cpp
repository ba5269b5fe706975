// The physics success of a design study (docs/design.md, "Physics success"): the `physics:`
// section and its errors, the cache in OUT/physics/, the rate on a box that one design holds and
// the other cannot open around, and the same results for 1 and 2 threads.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "design_files.hpp"
#include "graspmap/design.hpp"
#include "graspmap/design_physics.hpp"
#include "graspmap/error.hpp"
#include "graspmap/input_file.hpp"

namespace graspmap::test {
namespace {

namespace fs = std::filesystem;

const std::string kDesigns = "base: robotiq-2f85\nsweep:\n  max_aperture: [0.03, 0.085]\n";

std::string physics_error(const TempDir& dir, const std::string& physics,
                          const std::string& objects = "objects: [objects/box.xyz]\n") {
  return design_error(dir, kDesigns + objects + kCoarseMap + physics);
}

TEST(DesignPhysicsFile, TheSectionSetsTrialsSeedTableAndTheProtocol) {
  TempDir dir;
  write_design_objects(dir);
  const std::string path = dir.write(
      "study.yaml", kDesigns + "objects: [{path: objects/box.xyz, collision: convex-hull}]\n" + kCoarseMap +
                        "physics: {trials: 7, seed: 3, table: false, timestep: 0.001, finger_force: 20}\n");
  const DesignStudy s = load_design(path, shipped());
  EXPECT_EQ(s.physics.trials, 7);
  EXPECT_EQ(s.physics.seed, 3u);
  EXPECT_FALSE(s.physics.table);
  EXPECT_EQ(s.physics.physics.timestep, 0.001);
  EXPECT_EQ(s.physics.physics.finger_force, 20);
  EXPECT_FALSE(s.physics.friction_given);
  EXPECT_EQ(s.objects[0].collision, "convex-hull");
  // Without the section: no physics.
  const std::string none = dir.write("none.yaml", kDesigns + "objects: [objects/box.xyz]\n" + kCoarseMap);
  EXPECT_EQ(load_design(none, shipped()).physics.trials, 0);
}

TEST(DesignPhysicsFile, ErrorsNameTheField) {
  TempDir dir;
  expect_field_error(physics_error(dir, "physics: {trials: 5, trails: 3}\n"), "physics.trails",
                     "unknown key");
  expect_field_error(physics_error(dir, "physics: {seed: 3}\n"), "physics.trials", "missing");
  expect_field_error(physics_error(dir, "physics: {trials: 0}\n"), "physics.trials", "must be >= 1");
  expect_field_error(physics_error(dir, "physics: {trials: 2.5}\n"), "physics.trials", "integer");
  expect_field_error(physics_error(dir, "physics: {trials: 5, seed: -1}\n"), "physics.seed", "integer");
  expect_field_error(physics_error(dir, "physics: {trials: 5, table: maybe}\n"), "physics.table",
                     "true or false");
  expect_field_error(physics_error(dir, "physics: {trials: 5, timestep: -1}\n"), "physics.timestep",
                     "must be");
  expect_field_error(physics_error(dir, "physics: {trials: 5, timestep: 0.05}\n"), "physics.timestep",
                     "<= 0.01");
  expect_field_error(physics_error(dir, "physics: {trials: 5, concavity: 0}\n"), "physics.concavity",
                     "must be");
  expect_field_error(physics_error(dir, "physics: [5]\n"), "physics", "");
  expect_field_error(physics_error(dir, "physics: {trials: 5}\n",
                                   "objects: [{path: objects/box.xyz, collision: nohulls}]\n"),
                     "objects[0].collision", "no such folder");
}

DesignStudy box_study(const TempDir& dir, int trials) {
  write_design_objects(dir);
  const std::string path = dir.write(
      "study.yaml", kDesigns + "objects: [objects/box.xyz]\n" + kCoarseMap + "metrics: {grade: 0.3, k: 5}\n" +
                        "physics: {trials: " + std::to_string(trials) + ", seed: 2}\n");
  return load_design(path, shipped());
}

DesignRun run_with_physics(const DesignStudy& study, const std::string& out, int threads) {
  DesignRunOptions o;
  o.threads = threads;
  DesignRun run = run_design(study, out, o);
  run_design_physics(study, out, run, o);
  return run;
}

TEST(DesignPhysics, AHeldBoxSucceedsAndATooSmallApertureHasNoTrials) {
  TempDir dir;
  const DesignStudy study = box_study(dir, 6);
  const std::string out = dir.file("out");
  const DesignRun run = run_with_physics(study, out, 2);
  ASSERT_EQ(run.jobs.size(), 2u);
  // 30 mm cannot open around the 40 mm box: no cell, no trial, rate 0 in the aggregate.
  ASSERT_TRUE(run.jobs[0].physics);
  const DesignPhysicsResult& small = *run.jobs[0].physics;
  EXPECT_EQ(run.jobs[0].metrics.cells_graspable, 0);
  EXPECT_EQ(small.trials, 0);
  EXPECT_TRUE(std::isnan(small.success_rate));
  EXPECT_TRUE(small.error.empty()) << small.error;
  // 85 mm holds the box by its faces: the top cells hold.
  ASSERT_TRUE(run.jobs[1].physics);
  const DesignPhysicsResult& big = *run.jobs[1].physics;
  EXPECT_TRUE(big.error.empty()) << big.error;
  EXPECT_EQ(big.trials, 6);
  EXPECT_GE(big.top_cells, 6);
  EXPECT_GE(big.successes, 5) << big.successes << " of " << big.trials;
  EXPECT_EQ(big.success_rate, double(big.successes) / 6.0);
  EXPECT_TRUE(fs::is_regular_file(fs::path(out) / big.file));

  const std::vector<DesignAggregate> a = design_aggregates(study, run);
  EXPECT_EQ(a[0].physics_success, 0.0);
  EXPECT_TRUE(std::isnan(a[0].physics_success_tried));
  EXPECT_EQ(a[1].physics_success, big.success_rate);
  EXPECT_EQ(a[1].physics_trials, 6);
  write_design_summary(study, run, out);
  const std::string json = read_input_file((fs::path(out) / "summary.json").string());
  EXPECT_NE(json.find("\"physics_success\": 0,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"physics\": {\"trials\": 6, \"seed\": 2"), std::string::npos) << json;
  const std::string csv = read_input_file((fs::path(out) / "summary.csv").string());
  EXPECT_NE(csv.find("physics_success,physics_success_tried"), std::string::npos) << csv;
}

TEST(DesignPhysics, ARerunRunsNoTrialAndANewSettingDoes) {
  TempDir dir;
  const DesignStudy study = box_study(dir, 3);
  const std::string out = dir.file("out");
  const DesignRun first = run_with_physics(study, out, 2);
  ASSERT_TRUE(first.jobs[1].physics);
  EXPECT_FALSE(first.jobs[1].physics->reused);
  const fs::path file = fs::path(out) / first.jobs[1].physics->file;
  const auto written = fs::last_write_time(file);
  const DesignRun second = run_with_physics(study, out, 2);
  for (std::size_t i = 0; i < 2; ++i) {
    ASSERT_TRUE(second.jobs[i].physics);
    EXPECT_TRUE(second.jobs[i].physics->reused) << i;
    EXPECT_EQ(second.jobs[i].physics->successes, first.jobs[i].physics->successes);
    EXPECT_EQ(second.jobs[i].physics->trials, first.jobs[i].physics->trials);
  }
  EXPECT_EQ(fs::last_write_time(file), written);
  // A partial cache file is run again; another seed is another file.
  fs::resize_file(file, fs::file_size(file) / 2);
  EXPECT_FALSE(run_with_physics(study, out, 2).jobs[1].physics->reused);
  DesignStudy reseeded = study;
  reseeded.physics.seed = 9;
  EXPECT_NE(design_physics_key(reseeded, first.jobs[1].job), design_physics_key(study, first.jobs[1].job));
  const DesignRun third = run_with_physics(reseeded, out, 2);
  EXPECT_FALSE(third.jobs[1].physics->reused);
  EXPECT_NE(third.jobs[1].physics->file, first.jobs[1].physics->file);
}

TEST(DesignPhysics, OneAndTwoThreadsGiveTheSameTrials) {
  TempDir dir;
  const DesignStudy study = box_study(dir, 4);
  const DesignRun one = run_with_physics(study, dir.file("one"), 1);
  const DesignRun two = run_with_physics(study, dir.file("two"), 2);
  ASSERT_TRUE(one.jobs[1].physics && two.jobs[1].physics);
  EXPECT_EQ(one.jobs[1].physics->file, two.jobs[1].physics->file);
  // The cache files hold every trial's cell and outcome: byte-identical.
  EXPECT_EQ(read_input_file((fs::path(dir.file("one")) / one.jobs[1].physics->file).string()),
            read_input_file((fs::path(dir.file("two")) / two.jobs[1].physics->file).string()));
}

TEST(DesignPhysics, AnUnreadableCollisionModelIsReportedAndTheBatchGoesOn) {
  TempDir dir;
  write_design_objects(dir);
  fs::create_directories(dir.path() / "hulls");  // a folder without meshes
  const std::string path =
      dir.write("study.yaml", kDesigns + "objects: [{path: objects/box.xyz, collision: hulls}]\n" +
                                  kCoarseMap + "physics: {trials: 2}\n");
  const DesignStudy study = load_design(path, shipped());
  const DesignRun run = run_with_physics(study, dir.file("out"), 2);
  ASSERT_TRUE(run.jobs[1].physics);
  EXPECT_NE(run.jobs[1].physics->error.find("hulls"), std::string::npos) << run.jobs[1].physics->error;
  const std::vector<DesignAggregate> a = design_aggregates(study, run);
  EXPECT_EQ(a[1].physics_failed, 1);
}

}  // namespace
}  // namespace graspmap::test
