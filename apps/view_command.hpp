#pragma once
// `graspmap view MAP.h5 -o view.html`: the 3D view of one map (docs/viewer.md, docs/cli.md).
#include <cstddef>
#include <string>

namespace CLI {
class App;
}

namespace graspmap::cli {

struct MapViewCommandOptions {
  std::string map;
  std::string output = "view.html";
  std::string cloud;  ///< empty: the map's input_file
  int top = 50;
  std::size_t points = 4000;
  bool quiet = false;
  bool json = false;
};

/// Registers the subcommand and its options on `app`.
CLI::App* add_view_command(CLI::App& app, MapViewCommandOptions& options);

int run_view_command(const MapViewCommandOptions& options);

}  // namespace graspmap::cli
