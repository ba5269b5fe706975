#pragma once
// Physics validation, step 2 (`graspmap validate`, docs/validation.md): which cells of a map are
// tried in simulation, running the trials in parallel, the statistics (success rates, ROC AUC of
// the grade and of each measure) and the output files.
// The trial itself is physics.hpp; the runner takes any trial function, so it is testable alone.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "graspmap/map.hpp"
#include "graspmap/physics.hpp"
#include "graspmap/progress.hpp"

namespace graspmap {

// ---------------------------------------------------------------------------------------------
// Trial selection

struct TrialSelectionParams {
  int stratified = 200;  ///< cells drawn across the grade range (stratified by grade decile)
  int top_k = 20;        ///< plus the map's top-k cells (best_cells order)
  /// plus this many cells drawn uniformly from the map's top ceil(10 %) cells that are not top-k
  /// (with the top-k: an unbiased estimate of the top 10 %'s success rate)
  int top10_sample = 50;
  std::uint64_t seed = 1;  ///< the draw is a pure function of (map, stratified, top_k, seed)
};

enum class TrialSource { Stratified, TopK, Top10Sample };
const char* to_string(TrialSource source);  ///< "stratified", "top_k", "top10_sample"

struct SelectedCell {
  const MapCell* cell = nullptr;  ///< points into the map's cells
  TrialSource source = TrialSource::Stratified;
  int decile = 0;  ///< grade_decile(cell->measures[kGrade])
};

/// Grade decile bin in 0..9: [i/10, (i+1)/10), 1.0 in bin 9, grades outside [0,1] in the nearest
/// end bin (the same bins as MapSummary::grade_histogram); -1 for a NaN grade.
int grade_decile(double grade);

/// The map's top ceil(10 %) cells (at least one; none for an empty map), best first
/// (best_cells order; cells with a NaN grade rank last).
std::vector<const MapCell*> top10_percent_cells(const GraspMap& map);

/// The cells to try: the top_k best cells, then `top10_sample` cells drawn without replacement
/// from the rest of top10_percent_cells (all of them when fewer), plus `stratified` other cells drawn without
/// replacement with an equal share per nonempty grade decile (a decile with fewer cells than its
/// share gives all of them and the rest is shared among the others; leftover units of an uneven
/// split go to the lowest deciles). Cells with a NaN grade are never drawn. No duplicates; sorted
/// by cell_id. Deterministic: std::mt19937_64(seed) with an unbiased rejection draw of its own
/// (not std::uniform_int_distribution, whose output is implementation-defined).
/// Throws graspmap::Error when stratified, top_k or top10_sample is negative.
std::vector<SelectedCell> select_trial_cells(const GraspMap& map, const TrialSelectionParams& params);

/// Uniform integer in [0, n) from the generator's raw 64-bit output (rejection of the biased
/// tail), the draw select_trial_cells uses; the same sequence on every platform. n must be > 0.
std::uint64_t uniform_index(std::mt19937_64& rng, std::uint64_t n);

// ---------------------------------------------------------------------------------------------
// Running trials

/// One worker's trial: the wrist pose (object frame) and an optional trajectory to fill.
using TrialFunction =
    std::function<TrialResult(const Eigen::Isometry3d& object_from_wrist, TrialRecord* record)>;
/// Makes one worker's trial function (called once per worker thread, so each owns its scratch).
using TrialFunctionFactory = std::function<TrialFunction()>;

/// The real trial: each worker gets its own TrialWorkspace for `trial` (which must outlive it).
TrialFunctionFactory physics_trial_factory(const PhysicsTrial& trial);

struct TrialRunParams {
  int threads = 0;         ///< worker threads, 0 = all cores; results do not depend on it
  int record_stride = 10;  ///< TrialRecord::stride of recorded trials
  /// Which trials to record (by index); empty = none.
  std::function<bool(std::size_t index)> record;
  /// Receives each recorded trajectory with its result, from the worker thread that ran it
  /// (so possibly concurrently).
  std::function<void(std::size_t index, const TrialRecord& record, const TrialResult& result)> on_record;
  /// Receives ProgressStage::PhysicsTrials (trials done, one report per trial) and cancels the
  /// run (graspmap::Cancelled) when it returns false.
  ProgressFn progress;
};

/// Runs trial i at poses[i] for every i, in parallel (one trial per task, one TrialFunction per
/// thread), and returns the results by index: identical for any thread count when the trial
/// function is deterministic. An exception thrown by a trial is rethrown (the first one).
std::vector<TrialResult> run_trials(const std::vector<Eigen::Isometry3d>& poses,
                                    const TrialFunctionFactory& factory, const TrialRunParams& params);

// ---------------------------------------------------------------------------------------------
// Statistics

/// ROC AUC of `scores` for predicting `positive`: the Mann-Whitney U / (n_pos * n_neg), i.e.
/// P(score of a positive > score of a negative) with ties counted 1/2. Non-finite scores are
/// left out. nullopt when either class is empty (after leaving those out). 1 = perfect
/// ranking, 0 = inverse, 0.5 = chance. Throws graspmap::Error when the sizes differ.
std::optional<double> roc_auc(const std::vector<double>& scores, const std::vector<bool>& positive);

struct RocPoint {
  double false_positive_rate = 0, true_positive_rate = 0;
};
/// The ROC curve (higher score = predicted positive): (0,0), then one point per distinct score
/// threshold from high to low, ending at (1,1); tied scores make one diagonal step, so the
/// trapezoid area under it equals roc_auc. Empty when roc_auc would be nullopt.
std::vector<RocPoint> roc_curve(const std::vector<double>& scores, const std::vector<bool>& positive);

/// True for the measures where a larger value means a better grasp (all but centroid_distance).
bool higher_is_better(Measure measure);

/// One executed trial.
struct ValidationTrial {
  std::size_t index = 0;  ///< position in the trial list (sorted by cell_id)
  MapCell cell;
  TrialSource source = TrialSource::Stratified;
  int decile = 0;
  TrialResult result;
};

struct RateStats {
  std::int64_t trials = 0, feasible = 0, successes = 0;
  /// successes / trials and successes / feasible; nullopt when the denominator is 0.
  std::optional<double> rate() const;
  std::optional<double> feasible_rate() const;
};

struct MeasureAuc {
  Measure measure = kGrade;
  bool higher_is_better = true;
  std::optional<double> auc;                  ///< roc_auc of the raw values (not flipped)
  std::int64_t positives = 0, negatives = 0;  ///< feasible trials with a finite value
};

struct ValidationSummary {
  RateStats all;
  std::map<std::string, std::int64_t> outcomes;  ///< count per to_string(TrialOutcome)
  std::vector<MeasureAuc> auc;                   ///< in Measure order (grade first)
  std::array<RateStats, 10> deciles{};           ///< every trial, by grade decile of its cell
  std::array<std::int64_t, 10> map_cells_per_decile{};
  /// Trials of the top-k and top10_sample sources whose cell is one of the map's
  /// top10_percent_cells (stratified trials are left out: they are not a uniform sample of them).
  RateStats top10_percent;
  std::int64_t top10_percent_cells = 0;  ///< how many cells the map's top 10 % are
  /// Estimated rates over all the top 10 % cells: the top-k cells among them are a census, the
  /// top10_sample trials a uniform sample of the others, so
  /// rate = (top-k successes + (cells - top-k cells) * sample rate) / cells. nullopt when some
  /// top 10 % cells are neither top-k nor represented by a sample trial.
  std::optional<double> top10_success_estimate, top10_feasible_estimate;
  RateStats top10_sample;  ///< trials of source top10_sample
  RateStats top_k;         ///< trials of source top_k
  RateStats stratified;    ///< trials of source stratified
};

/// The statistics of executed trials (over the map they came from). AUCs use the feasible
/// trials only (TrialResult::feasible: neither infeasible nor table_collision), success = the
/// positive class.
ValidationSummary summarize_validation(const GraspMap& map, const std::vector<ValidationTrial>& trials);

// ---------------------------------------------------------------------------------------------
// The whole run and its outputs

struct ValidationParams {
  PhysicsParams physics;  ///< the trial protocol (friction: the map's by default)
  TrialSelectionParams selection;
  int threads = 0;                          ///< 0 = all cores
  bool record_all = false;                  ///< record every trial's trajectory (run_validation's on_record)
  std::optional<std::size_t> record_trial;  ///< or this trial index's only
  int record_stride = 10;
};

/// The friction and object mass of trials on `map`'s cells: the map's `friction` and
/// `object_mass` parameters (what its measures assumed) unless given (friction_given /
/// mass_given); maps without them keep `params`' values. False when the friction was not given
/// and the map stores none (the caller warns).
bool use_map_physics(const GraspMap& map, PhysicsParams& params, bool friction_given, bool mass_given);

/// Whether the trials had a table (the map's support plane) and how the object settled on it.
struct TableInfo {
  bool used = false;
  std::string note;                   ///< why (not): "the map's support plane", "--no-table", ...
  std::optional<SupportPlane> plane;  ///< the table in the map's object frame, when used
  double settle_shift = 0;            ///< m: the object's origin moved this much while settling
  double settle_rotation = 0;         ///< rad: and turned this much
};

/// Provenance, printed and stored in summary.json.
struct ValidationInfo {
  TableInfo table;
  std::string map_file;
  std::string object_file;
  std::string object_hash;  ///< FNV-1a of the object file ("" when not read)
  std::string geometry;     ///< "collision hulls: DIR (n pieces)" or "spheres: ..."
  std::string gripper_name;
  std::vector<std::string> warnings;
};

struct ValidationRun {
  std::vector<ValidationTrial> trials;  ///< by index = sorted by cell_id
  ValidationSummary summary;
  double wall_time = 0;  ///< seconds spent running the trials
  double trials_per_second = 0;
};

/// Receives a trajectory asked for by ValidationParams::record_all / record_trial, with the
/// trial's result filled in, from the worker thread that ran it (so possibly concurrently).
using TrialRecordFn = std::function<void(const ValidationTrial& trial, const TrialRecord& record)>;

/// Selects the cells, runs the trials with `factory` and summarises them; recorded trajectories
/// go to `on_record` (none are recorded without it). `progress` receives ProgressStage::PhysicsTrials
/// and cancels the run (graspmap::Cancelled) when it returns false. Throws graspmap::Error on an
/// empty map, a record_trial past the last trial, or a failing trial.
ValidationRun run_validation(const GraspMap& map, const TrialFunctionFactory& factory,
                             const ValidationParams& params, const TrialRecordFn& on_record = {},
                             const ProgressFn& progress = {});

}  // namespace graspmap
