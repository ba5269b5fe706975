#pragma once
// The physics success of a design study (docs/design.md, "Physics success"; graspmap::physics):
// `graspmap validate`'s trials on a seeded uniform sample of each map's top 10 % cells, with the
// map's support plane as the table, cached next to the maps in OUT/physics/.
#include <string>

#include "graspmap/design.hpp"

namespace graspmap {

/// The hash naming a job's trials: FNV-1a 64 (16 hex digits) of the job's map key, the number of
/// trials, the seed, the table switch, every PhysicsParams field as given (friction and mass
/// marked "map" when taken from the map), the collision model (for a hull folder, each file's
/// name and FNV-1a hash) and its parameters. Not the thread count (results do not depend on it).
std::string design_physics_key(const DesignStudy& study, const DesignJob& job);

/// For every job of `run` with a map (this rank's jobs), runs study.physics.trials trials on a
/// uniform sample (select_trial_cells: top10_sample with study.physics.seed) of the map's
/// top10_percent_cells, or reads them from out_dir/physics/<key>-<hash>.json when that file
/// holds them; a computed result is written there atomically, so a rerun runs no trial. Sets
/// each such job's DesignJobResult::physics; a map without cells gets 0 trials (rate NaN), a job
/// whose trials cannot run (its collision model unreadable, ...) gets its error. Results are
/// identical for any thread count. Does nothing without a `physics:` section (trials 0).
/// options.threads (-1: the study's map.threads) sets the trials' threads; options.progress
/// receives ProgressStage::PhysicsTrials over this run's jobs (jobs done), and cancels.
void run_design_physics(const DesignStudy& study, const std::string& out_dir, DesignRun& run,
                        const DesignRunOptions& options = {});

}  // namespace graspmap
