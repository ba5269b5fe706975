#pragma once
// OUT/report.html of a design study (graspmap::io; docs/design.md, "Report"): one self-contained
// page from OUT/summary.json and the maps it names — the summary table, a bar chart per metric,
// per-object small multiples, a Pareto view of coverage against the gripper's opening, and a 3D
// view of each (design, object) map's best grasps (docs/viewer.md). Metrics are read generically:
// every number of a design's `aggregate` and of its objects' entries gets its column and charts.
#include <cstddef>
#include <string>

#include "graspmap/progress.hpp"

namespace graspmap {

struct DesignReportOptions {
  int top = 20;                   ///< grasps drawn per (design, object) in the 3D view
  std::size_t max_points = 2000;  ///< object points drawn at most, per object
  WarningFn warning;              ///< objects whose points could not be read (the view skips them)
};

/// The page's text for the study in `out_dir` (reads out_dir/summary.json and its maps).
/// Throws graspmap::Error naming summary.json when it is missing or not a design summary.
std::string design_report_html(const std::string& out_dir, const DesignReportOptions& options = {});

/// Writes out_dir/report.html atomically (design_report_html).
void write_design_report(const std::string& out_dir, const DesignReportOptions& options = {});

}  // namespace graspmap
