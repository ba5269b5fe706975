#pragma once
// Gripper design studies (graspmap::io; docs/design.md): a design file lists gripper variants
// (files, shipped names, or a base gripper with parameter sweeps), an object set and the map and
// metric settings; a batch computes every (design, object) map into OUT/maps/, cached by a
// content hash, and summarises them with metrics that compare grippers fairly
// (design_metrics.hpp). Jobs are independent and each writes its own file atomically, so a batch
// resumes after an interruption and may be split across processes (DesignRunOptions::ranks).
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "graspmap/design_metrics.hpp"
#include "graspmap/gripper.hpp"
#include "graspmap/map_builder.hpp"
#include "graspmap/physics.hpp"
#include "graspmap/preprocess.hpp"
#include "graspmap/progress.hpp"

namespace graspmap {

/// One gripper variant of a study.
struct DesignVariant {
  std::string name;    ///< unique in the study: the gripper's name, plus "key=value" per swept field
  std::string source;  ///< the gripper file it came from
  GripperModel gripper;
  /// The swept fields' values (gripper YAML key path -> value; empty for a listed gripper).
  std::map<std::string, double> swept;
};

/// One object of a study: a cloud or mesh file with its support and mass.
struct DesignObject {
  std::string path;            ///< as resolved (relative entries against the design file's folder)
  std::string name;            ///< the path relative to the design file's folder (unique in the study)
  SupportParams support;       ///< `support:`, as compute's --support (default auto)
  std::optional<double> mass;  ///< `mass:` (kg); none = the map settings' object_mass
  std::string file_hash;       ///< file_fnv1a64 of the file, taken when the study is loaded
  /// `collision:`, the physics trials' collision model (collision_model.hpp): a folder of convex
  /// hulls (resolved), "convex-hull" (of the mesh) or "pieces" (of the points, the default).
  std::string collision = "pieces";
};

/// `physics:` (docs/design.md, "Physics success"): physics trials (`graspmap validate`'s protocol)
/// on a seeded uniform sample of each map's top 10 % cells (top10_percent_cells).
struct DesignPhysicsParams {
  int trials = 0;          ///< cells tried per (design, object); 0: no physics (no `physics:` section)
  std::uint64_t seed = 1;  ///< the sample's seed (select_trial_cells' top10_sample draw)
  bool table = true;       ///< the object rests on the map's support plane (maps without one: free)
  /// The protocol. friction and object_mass are the map's (what its measures assumed) unless
  /// the section gives them (friction_given, mass_given).
  PhysicsParams physics;
  bool friction_given = false, mass_given = false;
  double concavity = 0.005, piece_depth = 0.03;  ///< m, the "pieces" collision model
};

struct DesignStudy {
  std::string source;  ///< the design file
  std::vector<DesignVariant> designs;
  std::vector<DesignObject> objects;
  MapParams map;                ///< `map:`: compute's map settings
  SamplingParams sampling;      ///< `map: points / mesh_spacing`: how meshes are sampled
  DesignMetricParams metrics;   ///< `metrics:`
  DesignPhysicsParams physics;  ///< `physics:`
};

struct DesignLoadOptions {
  /// The folder of the shipped grippers (bare names like "robotiq-2f85" resolve there); empty:
  /// only files.
  std::string gripper_dir;
};

/// Parses and validates a design file's text (docs/design.md). Every problem — an unknown or
/// duplicate field, an empty sweep or gripper list, a sweep value that makes an invalid gripper,
/// a missing object file or a glob that matches nothing, no objects, a map or metric setting out
/// of range — throws graspmap::Error with one line naming `source` and the field, e.g.
/// "study.yaml: field 'sweep.max_aperture[2]': value 2: ... (line 7)". `folder` resolves relative
/// paths. Reads (and hashes) every object file, computes no map.
DesignStudy parse_design(const std::string& yaml_text, const std::string& source, const std::string& folder,
                         const DesignLoadOptions& options = {});
/// parse_design of a file, relative paths against its folder.
DesignStudy load_design(const std::string& path, const DesignLoadOptions& options = {});

/// One (design, object) map of a study.
struct DesignJob {
  std::size_t design = 0, object = 0;  ///< indices into DesignStudy::designs and ::objects
  std::string key;                     ///< 16 hex digits: design_job_key
  std::string map_file;                ///< "maps/<key>.h5", relative to the output folder
};

/// The content hash of a job: FNV-1a 64 of the gripper's parameters (every field of the model),
/// the object file's hash, its support, mass and sampling, every map setting that changes a map
/// (not `threads`: maps are the same for any thread count) and the map format version.
std::string design_job_key(const DesignStudy& study, std::size_t design, std::size_t object);

/// Every job, object by object (each object is prepared once for all designs), designs in order.
std::vector<DesignJob> design_jobs(const DesignStudy& study);

/// The physics trials of one job (run_design_physics, design_physics.hpp).
struct DesignPhysicsResult {
  std::string file;     ///< "physics/<map key>-<trial settings hash>.json", relative to the output folder
  bool reused = false;  ///< read from the cache file, no trial run
  std::int64_t top_cells = 0;  ///< the map's top 10 % cells (the sampled population)
  std::int64_t trials = 0, feasible = 0, successes = 0;
  /// successes / trials (NaN: no trial, the map has no cell); an estimate of the top 10 %'s rate.
  double success_rate = std::numeric_limits<double>::quiet_NaN();
  std::string error;  ///< the trials could not run (e.g. an unreadable collision model); counts empty
  double seconds = 0;
};

/// What became of one job.
struct DesignJobResult {
  DesignJob job;
  enum class Status { Computed, Reused, Failed } status = Status::Failed;
  std::string error;   ///< Failed: the one-line reason
  double seconds = 0;  ///< wall time of this job (loading, building, writing, metrics)
  MapMetrics metrics;  ///< when not Failed
  /// With a `physics:` section, after run_design_physics (none for a failed job).
  std::optional<DesignPhysicsResult> physics;
};

/// "computed", "reused", "failed": the names in the summary files.
const char* to_string(DesignJobResult::Status status);

struct DesignRunOptions {
  /// This process takes the jobs whose index i (in design_jobs order) has i % ranks == rank; the
  /// others are left to other processes (they share the output folder).
  int rank = 0, ranks = 1;
  /// When set, hands out the jobs instead of rank/ranks: each call returns the index (in
  /// design_jobs order) of this process's next job (increasing, so that an object's jobs follow each
  /// other), or none when every job has been handed out. The processes sharing the output folder must get
  /// disjoint indices (the CLI's MPI front end takes them from a counter shared by the ranks,
  /// docs/design.md).
  std::function<std::optional<std::size_t>()> next_job;
  int threads = -1;  ///< -1: the study's map.threads
  /// Progress over the whole batch: ProgressStage::Batch, jobs done of this rank's jobs (with
  /// next_job: of every job, those of other processes never counting as done).
  ProgressFn progress;
  WarningFn warning;  ///< the objects' warnings, "<object>: ..."
};

struct DesignRun {
  std::vector<DesignJobResult> jobs;  ///< this rank's jobs, in design_jobs order
  int computed = 0, reused = 0, failed = 0;
};

/// Runs this rank's jobs into `out_dir`/maps/ (created): a job whose map file exists and reads
/// back as a map of that gripper and object file is reused, any other is computed and written
/// atomically, so a rerun computes nothing and an interrupted run loses at most the map in
/// progress. A job that fails (an object file that cannot be read or prepared, a map that cannot
/// be built) is recorded with its error and the batch goes on; graspmap::Cancelled (progress
/// returned false) stops it. Throws graspmap::Error when `out_dir` cannot be written.
DesignRun run_design(const DesignStudy& study, const std::string& out_dir,
                     const DesignRunOptions& options = {});

/// The aggregate metrics of each design (in study order) over its jobs in `run`.
std::vector<DesignAggregate> design_aggregates(const DesignStudy& study, const DesignRun& run);

/// Writes `out_dir`/summary.csv and `out_dir`/summary.json (atomically) for these results: one
/// row per job and one per design with the metrics over its objects (docs/design.md, "Output").
void write_design_summary(const DesignStudy& study, const DesignRun& run, const std::string& out_dir);

}  // namespace graspmap
