// graspmap command-line tool: argument parsing only; the work is in commands.cpp and the library.
// Exit codes: 0 ok, 1 input or runtime error (one-line message), 2 usage error.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string_view>

#include "commands.hpp"
#include "design_command.hpp"
#include "field_option.hpp"
#include "graspmap/atomic_file.hpp"
#include "graspmap/error.hpp"
#include "graspmap/version.hpp"
#include "json_output.hpp"
#include "number_checks.hpp"
#include "output_flags.hpp"
#include "parameter_flags.hpp"
#include "plan_command.hpp"
#include "validate_command.hpp"
#include "view_command.hpp"

namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

struct ComputeText {  // compute options parsed after CLI11
  std::string frame, method, pick, viewpoint, support = "auto", up;
  double cone_deg = 0;  // set from SurfaceScanParams::normal_cone
  bool keep_outside_cone = false;
  bool no_wrench = false;
  bool wrench = false;  // --wrench: the default since the fast epsilon, kept for older scripts
};

void add_compute(CLI::App& app, graspmap::cli::ComputeOptions& o, ComputeText& t) {
  using namespace graspmap::cli;
  auto* c = app.add_subcommand("compute", "Build a graspability map from a point cloud or mesh");
  c->add_option("INPUT", o.input,
                "Object cloud (.pcd .ply .xyz .txt .pts) or mesh (.obj .stl .off, .ply with faces), metres")
      ->required();
  c->add_option("--gripper,-g", o.gripper,
                "Gripper YAML, or the name of a shipped one (robotiq-2f85, franka-hand, radial-3f)")
      ->default_val("robotiq-2f85");
  c->add_option("--output,-o", o.output, "Map file to write (HDF5)")->default_val("map.h5");
  c->add_option("--method", t.method, "Cell generator: surface (fast) or volume (exhaustive)")
      ->check(CLI::IsMember({"surface", "volume"}))
      ->default_val("surface");
  add_field_options(c, o.map, graspmap::map_param_fields(), map_flags());
  c->add_option("--frame", t.frame, "Object frame axes: input or pca")
      ->check(CLI::IsMember({"input", "pca"}))
      ->default_val("input");
  c->add_option("--reference", o.reference,
                "Compute in this map's object frame and on its grid, so that the two maps compare "
                "(excludes --resolution, --orientations, --frame)")
      ->excludes(c->get_option("--resolution"))
      ->excludes(c->get_option("--orientations"))
      ->excludes(c->get_option("--frame"));
  c->add_option("--points", o.object.sampling.point_count, "Points sampled from a mesh")
      ->default_val(5000)
      ->check(CLI::Range(1, 100000000));
  c->add_option("--mesh-spacing", o.object.sampling.spacing,
                "Sample a mesh at this point spacing instead (m)")
      ->check(at_least(0));
  c->add_option("--downsample", o.object.downsample, "Voxel-downsample the cloud to this spacing (m)")
      ->check(at_least(0));
  c->add_flag("--segment", o.object.segment, "Remove the dominant plane and keep one cluster");
  c->add_option("--pick", t.pick, "With --segment: keep the cluster nearest x,y,z");
  c->add_option("--viewpoint", t.viewpoint, "Sensor position x,y,z (orients estimated normals)");
  c->add_flag("--estimate-normals", o.object.recompute_normals, "Ignore normals stored in the file");
  c->add_option("--support", t.support,
                "Plane the object rests on: auto (a --segment scene's table, else the lowest point along "
                "--up), none, z=H (along --up) or plane=a,b,c,d (input frame, normal toward the object)")
      ->default_val("auto");
  c->add_option("--up", t.up, "Up direction x,y,z of the input frame (default 0,0,1)");
  add_field_options(c, o.map.simulation, graspmap::simulation_param_fields(), simulation_flags());
  add_field_options(c, o.map.measures, graspmap::measure_param_fields(), measure_flags());
  add_field_options(c, o.map.acceptance, graspmap::acceptance_param_fields(), acceptance_flags());
  c->add_flag("--keep-outside-friction-cone", t.keep_outside_cone,
              "Keep grasps that fail the friction-cone test too");
  c->add_flag(
      "--accept-single-view", o.map.acceptance.single_view,
      "Apply --min-support, --max-centroid-distance and the friction-cone test to single-view clouds too");
  const auto& cone = find_field(graspmap::surface_scan_param_fields(), "normal_cone");
  c->add_option("--normal-cone", t.cone_deg, std::string(cone.help) + " (degrees)")
      ->default_val(o.map.surface.normal_cone / kDegree)
      ->check(number_check("within [0, 90]",
                           [max = cone.max / kDegree](double v) { return v >= 0 && v <= max + 1e-9; }));
  add_field_options(c, o.map.surface, graspmap::surface_scan_param_fields(), surface_flags());
  c->add_option("--weights", o.weights_file, "Grade weights YAML (see config/grade-weights.yaml)");
  CLI::Option* no_wrench = c->add_flag(
      "--no-wrench", t.no_wrench,
      "Leave out the classical wrench measures (force closure, epsilon_l1, grasp matrix; a fraction "
      "of a millisecond per kept cell): NaN in the map");
  c->add_flag("--wrench", t.wrench,
              "Compute the wrench measures: the default (the flag is kept so that older scripts run)")
      ->excludes(no_wrench);
  c->add_flag("--volume", o.map.measures.volume,
              "Also the GWS volume gws_volume_l1 (about 20 ms per kept cell)");
  c->add_flag("--linf", o.map.measures.linf, "Also epsilon_linf (seconds per kept cell)");
  graspmap::cli::add_output_flags(c, o.json, o.quiet,
                                  "Print the map summary as JSON (docs/schemas/map-summary.schema.json)");
}

void add_view(CLI::App& app, const std::string& name, const std::string& help, graspmap::cli::ViewOptions& o,
              int k, bool two_maps, const std::string& schema) {
  auto* c = app.add_subcommand(name, help);
  c->add_option("MAP", o.map, "Map file (HDF5)")->required();
  if (two_maps) c->add_option("MAP_B", o.other_map, "Second map (the reference)")->required();
  if (k > 0) c->add_option("-k", o.k, "Number of poses")->default_val(k)->check(CLI::Range(0, 100000000));
  graspmap::cli::add_output_flags(c, o.json, o.quiet, "JSON output (docs/schemas/" + schema + ")");
}

/// CLI11's message, except for a first word that is no subcommand: CLI11 then says "A subcommand
/// is required", which hides the typo.
std::string usage_error_text(CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-' || !app.get_subcommands().empty()) return e.what();
  std::string names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    names += (names.empty() ? "" : ", ") + sub->get_name();
  return "unknown subcommand '" + std::string(argv[1]) + "' (subcommands: " + names + ")";
}

/// Prints an error as one line on stderr, as JSON (docs/schemas/error.schema.json) in --json mode;
/// returns the exit code.
int report(bool json, const std::string& kind, const std::string& message, int exit_code) {
  if (json)
    std::cerr << graspmap::cli::error_json(kind, message, exit_code).dump() << "\n";
  else
    std::cerr << "graspmap: " << (kind == "usage" ? "usage error: " : "error: ") << message << "\n";
  return exit_code;
}

/// Every subcommand's options: names, default, whether a flag, help. The source that the test of
/// docs/cli.md reads (`graspmap --options-json`).
nlohmann::json options_json(CLI::App& app) {
  nlohmann::json out = nlohmann::json::object();
  for (CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    nlohmann::json options = nlohmann::json::array();
    for (const CLI::Option* o : sub->get_options()) {
      if (o->get_lnames().size() == 1 && o->get_lnames()[0] == "help") continue;
      nlohmann::json names = nlohmann::json::array();
      for (const std::string& n : o->get_lnames()) names.push_back("--" + n);
      for (const std::string& n : o->get_snames()) names.push_back("-" + n);
      if (o->get_positional() && names.empty()) names.push_back(o->get_name(true));
      const std::string def = o->get_default_str();
      options.push_back(
          {{"names", names},
           {"positional", o->get_positional() && o->get_lnames().empty() && o->get_snames().empty()},
           {"flag", o->get_expected_min() == 0},
           {"required", o->get_required()},
           {"default", def.empty() ? nlohmann::json(nullptr) : nlohmann::json(def)},
           {"help", o->get_description()}});
    }
    out[sub->get_name()] = {{"help", sub->get_description()}, {"options", options}};
  }
  return out;
}

}  // namespace

// NOLINTNEXTLINE(bugprone-exception-escape): only std::bad_alloc can escape, before any output
int main(int argc, char** argv) {
  CLI::App app{"graspmap: graspability maps from object point clouds", "graspmap"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(graspmap::version()));

  graspmap::cli::ComputeOptions compute;
  ComputeText compute_text;
  add_compute(app, compute, compute_text);
  graspmap::cli::ViewOptions info, best, compare;
  add_view(app, "info", "Summarise a map: counts, grade histogram, best poses, timings", info, 5, false,
           "map-summary.schema.json");
  add_view(app, "best", "Best poses of a map (position + quaternion w,x,y,z, both frames)", best, 10, false,
           "best.schema.json");
  app.get_subcommand("best")->add_flag("--observed-only", best.observed_only,
                                       "Skip cells with a finger closing through unobserved space");
  add_view(app, "compare", "Compare map A with reference map B on the same grid", compare, 0, true,
           "comparison.schema.json");
  graspmap::cli::ValidateOptions validate;
  graspmap::cli::add_validate_command(app, validate);
  graspmap::cli::PlanOptions plan;
  graspmap::cli::add_plan_command(app, plan);
  graspmap::cli::DesignOptions design;
  graspmap::cli::add_design_command(app, design);
  graspmap::cli::MapViewCommandOptions map_view;
  graspmap::cli::add_view_command(app, map_view);
  graspmap::cli::ScanCommandOptions scan;
  bool no_noise = false;
  auto* sc = app.add_subcommand("scan",
                                "Simulate a depth camera view of a mesh (Embree ray casting + sensor noise)");
  sc->add_option("MESH", scan.mesh, "Mesh (.obj .stl .off .ply), metres")->required();
  sc->add_option("--output,-o", scan.output, "Organised PCD to write (several views: NAME-000.pcd, ...)")
      ->default_val("view.pcd");
  sc->add_option("--direction", scan.direction,
                 "Camera position relative to the target, as a direction x,y,z")
      ->default_val("1,0,0");
  sc->add_option("--distance", scan.distance, "Camera distance from the target (m)")
      ->default_val(0.6)
      ->check(graspmap::cli::positive());
  sc->add_option("--target", scan.target, "Point looked at x,y,z (default: the mesh's bounding-box centre)");
  sc->add_option("--views", scan.views, "Views spread on a sphere instead of one direction")
      ->check(CLI::Range(1, 10000));
  sc->add_option("--width", scan.scan.camera.width, "Image width (px)")->default_val(640);
  sc->add_option("--height", scan.scan.camera.height, "Image height (px)")->default_val(480);
  sc->add_option("--fx", scan.scan.camera.fx, "Focal length x (px)")->default_val(615.0);
  sc->add_option("--fy", scan.scan.camera.fy, "Focal length y (px)")->default_val(615.0);
  sc->add_option("--cx", scan.scan.camera.cx, "Principal point x (px)")->default_val(319.5);
  sc->add_option("--cy", scan.scan.camera.cy, "Principal point y (px)")->default_val(239.5);
  sc->add_option("--seed", scan.scan.noise.seed, "Noise seed (view i uses seed + i)")->default_val(1);
  sc->add_flag("--no-noise", no_noise, "Exact depths: no noise, quantisation or grazing-angle drop");
  sc->add_flag("--ascii", scan.ascii, "Write ascii PCD instead of binary");
  graspmap::cli::add_output_flags(sc, scan.json, scan.quiet,
                                  "Print the views written as JSON (docs/schemas/scan.schema.json)");

  std::string contacts;
  bool quality_json = true, quality_quiet = false;
  auto* quality = app.add_subcommand("quality", "Wrench-space measures of a contact set (JSON in, JSON out)");
  quality
      ->add_option("CONTACTS", contacts, "JSON file with {\"contacts\": [{\"position\", \"normal\"}, ...]}")
      ->required();
  graspmap::cli::add_output_flags(
      quality, quality_json, quality_quiet,
      "JSON output, the default and only format (docs/schemas/quality.schema.json)");

  if (argc == 2 && std::string_view(argv[1]) == "--options-json") {  // docs/development.md
    std::cout << options_json(app).dump(2) << "\n";
    return 0;
  }
  // --json anywhere on the line: errors too are JSON, also those found while parsing.
  const bool json_errors =
      std::any_of(argv + 1, argv + argc, [](const char* a) { return std::string_view(a) == "--json"; });
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return report(json_errors, "usage", usage_error_text(app, e, argc, argv) + " (see graspmap --help)", 2);
  }
  graspmap::install_temporary_file_cleanup();  // Ctrl-C or SIGTERM during a write: no temporary left

  try {
    const std::string sub = app.get_subcommands().front()->get_name();
    if (sub == "compute") {
      const ComputeText& t = compute_text;
      compute.map.method =
          t.method == "volume" ? graspmap::ScanMethod::Volume : graspmap::ScanMethod::Surface;
      compute.object.object.frame = t.frame == "pca" ? graspmap::FrameMode::PCA : graspmap::FrameMode::Input;
      compute.map.surface.normal_cone = t.cone_deg * kDegree;
      if (t.keep_outside_cone) compute.map.acceptance.friction_cone = false;
      if (t.no_wrench) compute.map.measures.wrench = false;
      if (!t.pick.empty()) compute.object.segmentation.pick = graspmap::cli::parse_vector3(t.pick, "--pick");
      if (!t.viewpoint.empty())
        compute.object.viewpoint = graspmap::cli::parse_vector3(t.viewpoint, "--viewpoint");
      graspmap::cli::parse_support(t.support, compute.object.support);
      if (!t.up.empty()) compute.object.support.up = graspmap::cli::parse_vector3(t.up, "--up");
      return graspmap::cli::run_compute(compute);
    }
    if (sub == "scan") {
      scan.scan.noise.enabled = !no_noise;
      return graspmap::cli::run_scan(scan);
    }
    if (sub == "info") return graspmap::cli::run_info(info);
    if (sub == "best") return graspmap::cli::run_best(best);
    if (sub == "compare") return graspmap::cli::run_compare(compare);
    if (sub == "quality") return graspmap::cli::run_quality(contacts);
    if (sub == "validate") return graspmap::cli::run_validate(validate);
    if (sub == "plan") return graspmap::cli::run_plan(plan);
    if (sub == "design") return graspmap::cli::run_design_command(design);
    if (sub == "view") return graspmap::cli::run_view_command(map_view);
  } catch (const graspmap::Error& e) {
    return report(json_errors, "error", graspmap::cli::with_option_names(e.what()), 1);
  } catch (const std::exception& e) {
    return report(json_errors, "error", e.what(), 1);
  }
  return 2;
}
