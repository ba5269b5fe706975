// Benchmark of Planner::plan on the real table captures in ../shared/data/clouds (the gpd mug and
// PCL's stereo mug scene) with the default parameters and the Robotiq 2F-85: capture in memory ->
// ranked grasps (segmentation, the mug's model and map with the scene as obstacles, selection).
// Run with --benchmark_repetitions=5 --benchmark_report_aggregates_only=true for medians; each
// capture is skipped with a message when ../shared is absent.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "graspmap/cloud_io.hpp"
#include "graspmap/gripper_io.hpp"
#include "graspmap/planner.hpp"

namespace {

using namespace graspmap;

const std::filesystem::path kClouds =
    std::filesystem::path(GRASPMAP_SOURCE_DIR) / ".." / "shared" / "data" / "clouds";

void BM_Plan(benchmark::State& state, const std::string& capture) {
  const std::filesystem::path file = kClouds / capture;
  if (!std::filesystem::exists(file)) {
    state.SkipWithError((file.string() + " is absent (../shared/data is not checked out)").c_str());
    return;
  }
  const Cloud scene = read_cloud(file.string());
  const Planner planner(load_gripper(std::string(GRASPMAP_SOURCE_DIR) + "/grippers/robotiq-2f85.yaml"));
  std::size_t grasps = 0;
  for (auto _ : state) {
    const PlanResult r = planner.plan(scene, Eigen::Isometry3d::Identity());
    grasps = r.grasps.size();
    benchmark::DoNotOptimize(grasps);
  }
  state.counters["grasps"] = double(grasps);
  state.counters["points"] = double(scene.points.size());
}

BENCHMARK_CAPTURE(BM_Plan, table_mug, std::string("gpd/table_mug.pcd"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Plan, table_scene_mug_stereo_textured,
                  std::string("pcl/table_scene_mug_stereo_textured.pcd"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
