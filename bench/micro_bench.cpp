// Micro-benchmarks: one grasp simulation, one cell evaluation (simulation + every measure),
// epsilon for 2/3/4-contact-patch sets, and a small whole surface map.
#include <benchmark/benchmark.h>

#include <cmath>

#include "analytic_shapes.hpp"
#include "graspmap/map_builder.hpp"
#include "graspmap/wrench.hpp"

namespace {

using namespace graspmap;

const ObjectModel& box() {
  static const ObjectModel model(test::box_cloud({0.04, 0.06, 0.08}, 0.002));
  return model;
}
const GripperModel& jaw() {
  static const GripperModel g = test::parallel_gripper();
  return g;
}

void BM_SimulateGrasp(benchmark::State& state) {
  const GraspSimulator sim(box(), jaw());
  SimulationWorkspace ws;
  GraspResult r;
  const Eigen::Isometry3d pose = test::top_down_pose({0, 0, 0.06});
  for (auto _ : state) {
    sim.simulate(pose, ws, r);
    benchmark::DoNotOptimize(r.fingers[0].travel);
  }
}
BENCHMARK(BM_SimulateGrasp);

void BM_EvaluateCell(benchmark::State& state) {
  MapParams params;
  params.measures.linf = state.range(0) != 0;
  const GridSpec grid = map_grid(box(), jaw(), params);
  const CellEvaluator evaluator(box(), jaw(), grid, params);
  const std::vector<std::int64_t> cells = surface_scan_cells(evaluator, params.surface, 1);
  SimulationWorkspace ws;
  GraspResult r;
  MapCell cell;
  bool free = false;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(evaluator.evaluate(cells[i], ws, r, cell, free));
    i = (i + 7919) % cells.size();
  }
}
BENCHMARK(BM_EvaluateCell)->Arg(0)->Arg(1)->ArgName("linf");

// k patches of 4 contacts each, spread evenly around a sphere's equator.
std::vector<Contact> ring_contacts(int patches) {
  std::vector<Contact> contacts;
  for (int p = 0; p < patches; ++p) {
    const double a = 2 * M_PI * p / patches;
    for (int c = 0; c < 4; ++c) {
      const double da = 0.05 * std::cos(M_PI / 2 * c), dz = 0.01 * std::sin(M_PI / 2 * c);
      const Eigen::Vector3d radial(std::cos(a + da), std::sin(a + da), 0);
      contacts.push_back({0.03 * radial + Eigen::Vector3d(0, 0, dz), -radial});
    }
  }
  return contacts;
}

void BM_Epsilon(benchmark::State& state) {
  const std::vector<Contact> contacts = ring_contacts(int(state.range(0)));
  WrenchParams params;
  params.torque_scale = 0.03;
  params.compute_linf = state.range(1) != 0;
  for (auto _ : state) benchmark::DoNotOptimize(wrench_measures(contacts, params).epsilon_l1);
}
BENCHMARK(BM_Epsilon)->ArgsProduct({{2, 3, 4}, {0, 1}})->ArgNames({"patches", "linf"});

void BM_SmallSurfaceMap(benchmark::State& state) {
  static const ObjectModel object(test::box_cloud({0.03, 0.04, 0.05}, 0.0025));
  MapParams params;
  params.resolution = 0.01;
  params.threads = 1;
  for (auto _ : state) benchmark::DoNotOptimize(build_map(object, jaw(), params).cells.size());
}
BENCHMARK(BM_SmallSurfaceMap)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
