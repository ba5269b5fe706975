// build_map: choose cells (volume or surface scan), evaluate them in parallel, assemble the map.
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <string>

#include "common/parameter_check.hpp"
#include "common/progress.hpp"
#include "graspmap/error.hpp"
#include "graspmap/map_builder.hpp"
#include "graspmap/so3_grid.hpp"
#include "graspmap/version.hpp"
#include "map/surface_scan.hpp"

namespace graspmap {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct ThreadState {
  EvaluationWorkspace workspace;
  MapCell cell;
};

// Work is cut into fixed blocks whose outputs are concatenated in block order, so the result
// does not depend on how TBB schedules blocks over threads.
struct BlockOutput {
  std::vector<MapCell> cells;
  std::int64_t evaluated = 0, collision_free = 0;
  OutcomeCounts outcomes;
};

using detail::Progress;

// Runs `body(item, state, out)` over items [0, n) in fixed blocks; returns the block outputs.
// Each item is `cells_per_item` cells of progress.
template <class Body>
std::vector<BlockOutput> run_blocks(std::int64_t n, std::int64_t block, std::int64_t cells_per_item,
                                    int threads, Progress& progress, const Body& body) {
  const std::int64_t blocks = (n + block - 1) / block;
  std::vector<BlockOutput> outputs(std::size_t(std::max<std::int64_t>(blocks, 0)));
  tbb::enumerable_thread_specific<ThreadState> states;
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(std::int64_t(0), blocks, [&](std::int64_t b) {
      if (progress.cancelled()) return;
      ThreadState& state = states.local();
      BlockOutput& out = outputs[std::size_t(b)];
      const std::int64_t end = std::min(n, (b + 1) * block);
      for (std::int64_t item = b * block; item < end; ++item) body(item, state, out);
      progress.add((end - b * block) * cells_per_item);
    });
  });
  progress.finish();
  return outputs;
}

void count_outcome(PoseOutcome outcome, const EvaluationWorkspace& workspace, const MapCell& cell,
                   const AcceptanceParams& acceptance, OutcomeCounts& counts) {
  switch (outcome) {
    case PoseOutcome::Collision:
      switch (workspace.grasp.collision) {
        case CollisionCause::Support:
          ++counts.collision_support;
          break;
        case CollisionCause::Obstacle:
          ++counts.collision_obstacle;
          break;
        default:
          ++counts.collision_object;
          break;
      }
      break;
    case PoseOutcome::TooFewContacts:
      ++counts.too_few_contacts;
      break;
    case PoseOutcome::Graspable:
      ++counts.graspable;
      break;
    case PoseOutcome::Rejected:
      switch (failed_acceptance_test(cell.measures, acceptance)) {
        case AcceptanceTest::Support:
          ++counts.rejected_support;
          break;
        case AcceptanceTest::FrictionCone:
          ++counts.rejected_friction_cone;
          break;
        case AcceptanceTest::CentroidDistance:
          ++counts.rejected_centroid_distance;
          break;
        case AcceptanceTest::Push:
          ++counts.rejected_push;
          break;
        default:
          ++counts.rejected_friction_load;
          break;
      }
      break;
  }
}

void evaluate_into(const CellEvaluator& evaluator, const AcceptanceParams& acceptance, std::int64_t cell_id,
                   ThreadState& state, BlockOutput& out) {
  ++out.evaluated;
  const PoseOutcome outcome = evaluator.evaluate_cell(cell_id, state.workspace, state.cell);
  if (outcome == PoseOutcome::Graspable) out.cells.push_back(state.cell);
  out.collision_free += outcome != PoseOutcome::Collision;
  count_outcome(outcome, state.workspace, state.cell, acceptance, out.outcomes);
}

void collect(std::vector<BlockOutput>& outputs, GraspMap& map) {
  std::size_t total = 0;
  for (const auto& o : outputs) total += o.cells.size();
  map.cells.reserve(total);
  for (auto& o : outputs) {
    map.counts.cells_evaluated += o.evaluated;
    map.counts.cells_collision_free += o.collision_free;
    map.outcomes += o.outcomes;
    for (auto& c : o.cells) map.cells.push_back(std::move(c));
    o.cells.clear();
  }
  map.counts.cells_graspable = std::int64_t(map.cells.size());
}

}  // namespace

OutcomeCounts& OutcomeCounts::operator+=(const OutcomeCounts& o) {
  collision_support += o.collision_support;
  collision_object += o.collision_object;
  collision_obstacle += o.collision_obstacle;
  too_few_contacts += o.too_few_contacts;
  rejected_support += o.rejected_support;
  rejected_friction_cone += o.rejected_friction_cone;
  rejected_centroid_distance += o.rejected_centroid_distance;
  rejected_push += o.rejected_push;
  rejected_friction_load += o.rejected_friction_load;
  graspable += o.graspable;
  return *this;
}

GridSpec map_grid(const ObjectModel& object, const GripperModel& gripper, const MapParams& params) {
  if (params.grid) {
    const GridSpec& g = *params.grid;
    if (!std::isfinite(g.resolution) || !(g.resolution > 0))
      throw Error("grid: resolution must be > 0, got " + std::to_string(g.resolution));
    if (!g.origin.allFinite()) throw Error("grid: origin is not finite");
    if ((g.dims.array() < 1).any())
      throw Error("grid: dims must be >= 1, got " + std::to_string(g.dims.x()) + " x " +
                  std::to_string(g.dims.y()) + " x " + std::to_string(g.dims.z()));
    if (!is_valid_orientation_count(g.orientation_count))
      throw Error("grid: orientation_count must be one of " + valid_orientation_counts() + ", got " +
                  std::to_string(g.orientation_count));
    const std::int64_t limit = std::min(params.max_cells, kMaxGridCells);
    const auto cells = checked_cell_count(g.dims, g.orientation_count);
    if (!cells || *cells > limit)
      throw Error("grid of " + std::to_string(g.dims.x()) + " x " + std::to_string(g.dims.y()) + " x " +
                  std::to_string(g.dims.z()) + " voxels x " + std::to_string(g.orientation_count) +
                  " orientations exceeds the limit of " + std::to_string(limit) + " cells");
    return g;
  }
  const GraspSimulator simulator(object, gripper, params.simulation);
  try {
    return make_grid(object.bounds(), std::max(simulator.reach(), gripper.reach()), params.resolution,
                     params.orientations, params.max_cells);
  } catch (const Error& e) {  // make_grid's messages name no file: name the object's
    if (object.source().empty()) throw;
    throw Error(object.source() + ": " + e.what());
  }
}

GraspMap build_map(const ObjectModel& object, const GripperModel& gripper, const MapParams& params,
                   const ProgressFn& progress_fn) {
  const auto t_start = Clock::now();
  if (!params.measures.wrench)
    for (Measure m : {kForceClosure, kEpsilonL1, kEpsilonLinf, kGwsVolumeL1, kMinSingularValue, kIsotropy})
      if (params.weights.weights[m] > 0)
        throw Error(std::string("grade weights: '") + std::string(measure_names()[m]) +
                    "' is weighted but the wrench measures are not computed (MeasureParams::wrench is off)");
  if (!params.measures.volume && params.weights.weights[kGwsVolumeL1] > 0)
    throw Error(
        "grade weights: 'gws_volume_l1' is weighted but it is not computed (MeasureParams::volume is off)");
  check(params);
  Progress setup(progress_fn, ProgressStage::Setup, 2);
  GraspMap map;
  map.grid = map_grid(object, gripper, params);
  setup.advance_to(1);
  map.method = params.method;
  map.version = version();
  map.gripper_name = gripper.name;
  map.gripper_yaml = gripper.yaml_text;
  map.input_from_object = object.input_from_object().matrix();
  map.object_points = object.size();
  map.object_radius = object.radius();
  map.weights = params.weights;
  map.finger_count = int(gripper.fingers.size());
  map.support = object.support();
  map.counts.cells_in_grid = map.grid.cell_count();
  const CellEvaluator evaluator(object, gripper, map.grid, params);  // mass, inertia, observation model
  setup.finish();
  if (const ObservationModel* obs = evaluator.observation()) {
    map.observation = Observation::SingleView;
    map.viewpoint = obs->viewpoint();
  } else {
    map.observation = object.viewpoint() ? Observation::NotComputed : Observation::Complete;
  }
  const int orientations = map.grid.orientation_count;

  std::vector<BlockOutput> outputs;
  std::int64_t support_dropped = 0;  // surface-scan candidates the support test dropped unsimulated
  if (params.method == ScanMethod::Volume) {
    // Every cell of the grid, simulated: the exhaustive baseline.
    Progress progress(progress_fn, ProgressStage::Evaluation, map.grid.cell_count());
    outputs =
        run_blocks(map.grid.voxel_count(), 64, orientations, params.threads, progress,
                   [&](std::int64_t voxel, ThreadState& state, BlockOutput& out) {
                     for (int o = 0; o < orientations; ++o)
                       evaluate_into(evaluator, params.acceptance, map.grid.cell_id(voxel, o), state, out);
                   });
    map.timings["candidates"] = 0;
  } else {
    const auto t0 = Clock::now();
    const std::vector<std::int64_t> cells =
        detail::surface_scan_cells(evaluator, params.surface, params.threads, progress_fn,
                                   detail::SurfacePruning::Lossless, &support_dropped);
    map.timings["candidates"] = seconds_since(t0);
    Progress progress(progress_fn, ProgressStage::Evaluation, std::int64_t(cells.size()));
    outputs = run_blocks(std::int64_t(cells.size()), 256, 1, params.threads, progress,
                         [&](std::int64_t i, ThreadState& state, BlockOutput& out) {
                           evaluate_into(evaluator, params.acceptance, cells[std::size_t(i)], state, out);
                         });
  }
  collect(outputs, map);
  map.outcomes.collision_support += support_dropped;
  map.timings["total"] = seconds_since(t_start);
  map.timings["evaluation"] = map.timings["total"] - map.timings["candidates"];
  MapParams resolved = params;
  resolved.resolution = map.grid.resolution;
  resolved.orientations = map.grid.orientation_count;
  resolved.measures = evaluator.measure_params();
  resolved.measures.object_mass = evaluator.object_context().mass;
  map.parameters = stored_parameters(resolved);
  map.parameters["surface_noise"] = object.noise();
  map.parameters["contact_band"] = evaluator.simulator().contact_band();
  map.parameters["acceptance_applied"] = evaluator.applies_acceptance() ? 1.0 : 0.0;
  // The cloud's viewpoint lay inside its hull and was dropped (ObjectModel::viewpoint_ignored).
  if (object.viewpoint_ignored()) map.parameters["viewpoint_ignored"] = 1.0;
  if (const ObservationModel* obs = evaluator.observation()) {
    map.parameters["observation_tolerance"] = obs->tolerance();
    map.parameters["observation_bin"] = obs->bin_size();
    map.parameters["observation_dilation"] = params.observation.dilation;
    map.parameters["observation_fov_margin"] = obs->fov_margin();
    map.parameters["observation_face_points"] = obs->face_points();
    map.parameters["observation_path_step"] = obs->path_step();
  }
  return map;
}

}  // namespace graspmap
