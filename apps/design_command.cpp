// `graspmap design DESIGN.yaml -o OUT/`: load and check the whole study, run its maps (cached),
// write the summary, print one line per design (or the summary as JSON).
#include "design_command.hpp"

#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "design_ranks.hpp"
#include "graspmap/atomic_file.hpp"
#include "graspmap/design.hpp"
#include "graspmap/design_physics.hpp"
#include "graspmap/design_report.hpp"
#include "graspmap/error.hpp"
#include "graspmap/input_file.hpp"
#include "output_flags.hpp"
#include "progress_bar.hpp"
#include "shipped_grippers.hpp"

namespace graspmap::cli {

namespace fs = std::filesystem;

CLI::App* add_design_command(CLI::App& app, DesignOptions& o) {
  auto* c =
      app.add_subcommand("design", "Compare gripper designs over an object set (maps cached in OUT/maps)");
  c->add_option("DESIGN", o.design, "Design file (YAML, docs/design.md)")->required();
  c->add_option("--output,-o", o.output, "Output folder: maps/, summary.csv, summary.json")
      ->default_val("design");
  c->add_option("--threads", o.threads,
                "Worker threads per map (default: the design file's map.threads, 0 = all)")
      ->check(CLI::Range(0, 4096));
  add_output_flags(c, o.json, o.quiet, "Print summary.json on stdout");
  return c;
}

namespace {

std::string fixed(double v, int digits) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : "-"; }

}  // namespace

int run_design_command(const DesignOptions& options) {
  DesignRanks ranks;  // under mpirun: MPI's ranks share the batch (docs/design.md, "Scale-out")
  DesignStudy study;
  const bool loaded = ranks.together([&] {
    protect_input(options.design);
    DesignLoadOptions load;
    load.gripper_dir = shipped_gripper_dir().string();
    study = load_design(options.design, load);  // every check before any map
    std::error_code ec;
    fs::create_directories(options.output, ec);
    if (ec) throw Error(options.output + ": cannot create the output folder: " + ec.message());
    check_output_path((fs::path(options.output) / "summary.json").string());
  });
  if (!loaded) return 1;  // rank 0 reports the error

  ProgressBar bar(!options.quiet && ranks.root());
  DesignRunOptions run_options;
  run_options.threads = options.threads;
  run_options.progress = bar.callback();
  run_options.warning = [](const std::string& w) { std::cerr << "graspmap: warning: " << w << "\n"; };
  DesignRun run;
  if (!ranks.run(study, options.output, run_options, run)) return 1;
  // Rank 0 has every rank's results: it runs the trials (with its threads; nothing without
  // `physics:`) and writes the summary.
  if (ranks.root()) run_design_physics(study, options.output, run, run_options);
  bar.finish();
  if (!ranks.root()) return 0;
  write_design_summary(study, run, options.output);
  write_design_report(options.output, {.warning = run_options.warning});  // report.html, from summary.json

  for (const DesignJobResult& r : run.jobs)
    if (r.status == DesignJobResult::Status::Failed)
      std::cerr << "graspmap: warning: " << study.designs[r.job.design].name << " on "
                << study.objects[r.job.object].name << " failed: " << r.error << "\n";
  if (options.json) {
    std::cout << read_input_file((fs::path(options.output) / "summary.json").string());
    return 0;
  }
  fmt::print("{} designs x {} objects: {} maps computed, {} reused, {} failed -> {}\n", study.designs.size(),
             study.objects.size(), run.computed, run.reused, run.failed,
             (fs::path(options.output) / "summary.csv").string());
  std::size_t width = 6;
  for (const DesignVariant& d : study.designs) width = std::max(width, d.name.size());
  fmt::print("{:<{}} {:>8} {:>9} {:>9} {:>9} {:>9} {:>9}\n", "design", width, "objects", "coverage", "good",
             "approach", "tolerance", "eps_top");
  const std::vector<DesignAggregate> aggregates = design_aggregates(study, run);
  for (std::size_t d = 0; d < study.designs.size(); ++d) {
    const DesignAggregate& a = aggregates[d];
    fmt::print("{:<{}} {:>8} {:>9} {:>9} {:>9} {:>9} {:>9}\n", study.designs[d].name, width,
               fmt::format("{}/{}", a.objects, a.objects + a.objects_failed), fixed(a.object_coverage, 3),
               fixed(a.good_cells, 1), fixed(a.approach_coverage, 3), fixed(a.pose_tolerance, 3),
               fixed(a.epsilon_top, 4));
  }
  return 0;
}

}  // namespace graspmap::cli
