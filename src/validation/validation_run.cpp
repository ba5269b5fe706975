// Running trials in parallel (results by index) and the whole validation run.
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <fmt/core.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>

#include "common/progress.hpp"
#include "graspmap/error.hpp"
#include "graspmap/queries.hpp"
#include "graspmap/validation.hpp"

namespace graspmap {

std::vector<TrialResult> run_trials(const std::vector<Eigen::Isometry3d>& poses,
                                    const TrialFunctionFactory& factory, const TrialRunParams& params) {
  if (!factory) throw Error("run_trials: no trial function");
  const std::int64_t n = std::int64_t(poses.size());
  std::vector<TrialResult> results(poses.size());
  tbb::enumerable_thread_specific<TrialFunction> workers([&] { return factory(); });
  std::mutex mutex;  // the first error
  detail::Progress progress(params.progress, ProgressStage::PhysicsTrials, n);
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  tbb::task_arena arena(params.threads > 0 ? params.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    // One trial per task (a trial costs milliseconds to seconds); each result goes to its index.
    tbb::parallel_for(
        tbb::blocked_range<std::int64_t>(0, n, 1),
        [&](const tbb::blocked_range<std::int64_t>& range) {
          for (std::int64_t i = range.begin(); i != range.end(); ++i) {
            if (failed.load() || progress.cancelled()) return;
            try {
              TrialFunction& trial = workers.local();
              const std::size_t index = std::size_t(i);
              const bool record = params.record && params.record(index);
              if (record) {
                TrialRecord rec;
                rec.stride = params.record_stride;
                results[index] = trial(poses[index], &rec);
                if (params.on_record) params.on_record(index, rec, results[index]);
              } else {
                results[index] = trial(poses[index], nullptr);
              }
              progress.add(1);
            } catch (...) {
              std::lock_guard<std::mutex> lock(mutex);
              if (!error) error = std::current_exception();
              failed = true;
              return;
            }
          }
        },
        tbb::simple_partitioner());
  });
  if (error) std::rethrow_exception(error);
  progress.finish();
  return results;
}

ValidationRun run_validation(const GraspMap& map, const TrialFunctionFactory& factory,
                             const ValidationParams& params, const TrialRecordFn& on_record,
                             const ProgressFn& progress) {
  if (map.cells.empty()) throw Error("map has no graspable cells: nothing to validate");
  const std::vector<SelectedCell> selected = select_trial_cells(map, params.selection);
  if (selected.empty())
    throw Error("no trials selected (TrialSelectionParams: stratified, top_k and top10_sample are all 0)");
  if (params.record_trial && *params.record_trial >= selected.size())
    throw Error(fmt::format("ValidationParams::record_trial: trial {} does not exist (trials 0..{})",
                            *params.record_trial, selected.size() - 1));

  ValidationRun run;
  run.trials.resize(selected.size());
  std::vector<Eigen::Isometry3d> poses(selected.size());
  for (std::size_t i = 0; i < selected.size(); ++i) {
    ValidationTrial& t = run.trials[i];
    t.index = i;
    t.cell = *selected[i].cell;
    t.source = selected[i].source;
    t.decile = selected[i].decile;
    poses[i] = object_from_wrist(t.cell);
  }

  TrialRunParams rp;
  rp.threads = params.threads;
  rp.record_stride = params.record_stride;
  rp.progress = progress;
  if (on_record && (params.record_all || params.record_trial)) {
    rp.record = [&](std::size_t i) {
      return params.record_all || (params.record_trial && *params.record_trial == i);
    };
    rp.on_record = [&](std::size_t i, const TrialRecord& record, const TrialResult& result) {
      ValidationTrial t = run.trials[i];  // a copy: the shared entry gets its result later
      t.result = result;
      on_record(t, record);
    };
  }

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<TrialResult> results = run_trials(poses, factory, rp);
  run.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.trials_per_second = run.wall_time > 0 ? double(results.size()) / run.wall_time : 0;
  for (std::size_t i = 0; i < results.size(); ++i) run.trials[i].result = std::move(results[i]);
  run.summary = summarize_validation(map, run.trials);
  return run;
}

}  // namespace graspmap
