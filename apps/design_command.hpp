#pragma once
// `graspmap design`: a gripper design study (docs/design.md, docs/cli.md).
#include <string>

namespace CLI {
class App;
}

namespace graspmap::cli {

struct DesignOptions {
  std::string design;             ///< the design file
  std::string output = "design";  ///< the output folder (maps/, summary.csv, summary.json)
  int threads = -1;               ///< -1: the design file's map.threads
  bool quiet = false;
  bool json = false;
};

/// Registers the subcommand and its options on `app`.
CLI::App* add_design_command(CLI::App& app, DesignOptions& options);

int run_design_command(const DesignOptions& options);

}  // namespace graspmap::cli
