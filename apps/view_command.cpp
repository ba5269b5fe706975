// `graspmap view MAP.h5 -o view.html`: options, then write_map_view (the library does the work).
#include "view_command.hpp"

#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>

#include "graspmap/atomic_file.hpp"
#include "graspmap/error.hpp"
#include "graspmap/map_view.hpp"
#include "output_flags.hpp"

namespace graspmap::cli {

CLI::App* add_view_command(CLI::App& app, MapViewCommandOptions& o) {
  auto* c = app.add_subcommand(
      "view", "Write a self-contained HTML page with a map's 3D view: object points, best grasps, support");
  c->add_option("MAP", o.map, "Map file (HDF5)")->required();
  c->add_option("--output,-o", o.output, "Page to write (HTML)")->default_val("view.html");
  c->add_option("-n", o.top, "Best grasps drawn as gripper outlines")
      ->default_val(50)
      ->check(CLI::Range(0, 100000));
  c->add_option("--cloud", o.cloud,
                "The object's cloud or mesh (default: the file the map names, input_file)");
  c->add_option("--points", o.points, "Object points drawn at most")
      ->default_val(4000)
      ->check(CLI::Range(1, 10000000));
  add_output_flags(c, o.json, o.quiet, "Print what was written as JSON (docs/schemas/view.schema.json)");
  return c;
}

int run_view_command(const MapViewCommandOptions& options) {
  if (!viewer_available()) throw Error(kNoViewerMessage);
  protect_input(options.map);
  if (!options.cloud.empty()) protect_input(options.cloud);
  MapViewOptions view;
  view.top = options.top;
  view.max_points = options.points;
  view.cloud = options.cloud;
  view.warning = [](const std::string& w) { std::cerr << "graspmap: warning: " << w << "\n"; };
  const MapViewResult r = write_map_view(options.map, options.output, view);
  if (options.json)
    std::cout << nlohmann::json({{"map", options.map},
                                 {"output", options.output},
                                 {"cloud", r.cloud},
                                 {"points", r.points},
                                 {"grasps", r.grasps}})
                     .dump(2)
              << "\n";
  else
    std::cout << options.output << ": " << r.grasps << " grasps, " << r.points << " points of " << r.cloud
              << "\n";
  return 0;
}

}  // namespace graspmap::cli
