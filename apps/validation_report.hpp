#pragma once
// The files `graspmap validate` writes (docs/validation.md): trials.csv, trials.json,
// summary.json, report.html and records/trial_<n>.json.
#include <string>

#include "graspmap/validation.hpp"

namespace graspmap::cli {

/// Writes OUT/trials.csv, OUT/trials.json, OUT/summary.json and OUT/report.html, each
/// atomically; creates `out_dir` when missing. Formats: docs/validation.md.
void write_validation_outputs(const GraspMap& map, const ValidationRun& run, const ValidationParams& params,
                              const ValidationInfo& info, const std::string& out_dir);

/// check_output_path for each file write_validation_outputs writes into `out_dir` (an existing
/// folder), so that a refused one fails before the trials.
void check_validation_outputs(const std::string& out_dir);

/// One line on the table of the trials: "plane 0 0 1 . p + 0 = 0 (the map's support plane);
/// the object settled 0.1 mm, 0.2 deg" or "none: ... (free-floating trials)".
std::string table_text(const TableInfo& table);

/// summary.json's text (what `graspmap validate --json` prints).
std::string validation_summary_json(const GraspMap& map, const ValidationRun& run,
                                    const ValidationParams& params, const ValidationInfo& info);

/// The JSON of one recorded trajectory of a trial of `map` (the trial with its grasp, as in
/// trials.json, and samples of poses as position + quaternion w,x,y,z, object frame).
/// `trial.result` is the trial's outcome (stored with the trajectory).
std::string trial_record_json(const GraspMap& map, const ValidationTrial& trial, const TrialRecord& record);

/// A TrialRecordFn that writes each trajectory of a validation of `map` (kept by reference: it
/// must outlive the function) to DIR/trial_<index>.json atomically (the folder is created now).
/// Throws graspmap::Error naming the folder when it cannot be created.
TrialRecordFn trial_record_writer(const GraspMap& map, const std::string& records_dir);

}  // namespace graspmap::cli
