// `graspmap validate MAP --object OBJECT [--gripper G] [--collision DIR] [--trials N] ...`:
// physics trials of a map's cells, statistics and report (docs/validation.md).
#include "validate_command.hpp"

#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "field_option.hpp"
#include "graspmap/atomic_file.hpp"
#include "graspmap/collision_model.hpp"
#include "graspmap/error.hpp"
#include "graspmap/file_hash.hpp"
#include "graspmap/gripper.hpp"
#include "graspmap/gripper_io.hpp"
#include "graspmap/map_io.hpp"
#include "number_checks.hpp"
#include "output_flags.hpp"
#include "progress_bar.hpp"
#include "shipped_grippers.hpp"
#include "validation_report.hpp"

namespace graspmap::cli {

namespace fs = std::filesystem;

CLI::App* add_validate_command(CLI::App& app, ValidateOptions& o) {
  PhysicsParams& p = o.params.physics;
  auto* c = app.add_subcommand("validate", "Run physics trials (MuJoCo) on a map's cells: success vs grade");
  c->add_option("MAP", o.map, "Map file (HDF5) written by graspmap compute")->required();
  c->add_option("--object", o.object,
                "Object file the map was built from (default: the map's input file, if it exists)");
  c->add_option("--gripper,-g", o.gripper,
                "Gripper YAML or shipped name (default: the gripper stored in the map; warns if it differs)");
  auto* collision_option = c->add_option(
      "--collision", o.collision,
      "Folder of convex collision hulls (*.obj/*.stl, input frame); default: a model of the points "
      "(--cloud-model)");
  c->add_flag("--collision-hull-of-object", o.object_hull,
              "One convex hull of the object mesh's vertices (exact for convex objects: cans, boxes)")
      ->excludes(collision_option);
  c->add_option(
       "--cloud-model", o.cloud_model,
       "Without --collision: 'pieces' (a convex decomposition of the points, the default) or 'spheres'")
      ->default_val("pieces")
      ->check(CLI::IsMember({"pieces", "spheres"}));
  c->add_option("--concavity", o.concavity, "Convex pieces: how far a piece may reach outside the points (m)")
      ->default_val(0.005)
      ->check(positive());
  c->add_option("--piece-depth", o.piece_depth,
                "Convex pieces: how deep inward the points are copied (m; at most half the local wall)")
      ->default_val(0.03)
      ->check(positive());
  c->add_option("--sphere-radius", o.sphere_radius, "Spheres (--cloud-model spheres): radius and spacing (m)")
      ->default_val(0.004)
      ->check(positive());
  c->add_flag("--no-table", o.no_table,
              "Free-floating object, no table (default: the object rests on the map's support plane)");
  c->add_flag("--segment", o.segment,
              "Without --collision: remove the table plane, keep the largest cluster");
  c->add_option("--output,-o", o.output, "Output folder")->default_val("validation");
  c->add_option("--trials", o.params.selection.stratified, "Cells drawn stratified by grade decile")
      ->default_val(200)
      ->check(CLI::Range(0, 100000000));
  c->add_option("--top-k", o.params.selection.top_k, "Plus the map's k best cells")
      ->default_val(20)
      ->check(CLI::Range(0, 100000000));
  c->add_option("--top10-sample", o.params.selection.top10_sample,
                "Plus this many cells drawn uniformly from the rest of the map's top 10 %")
      ->default_val(50)
      ->check(CLI::Range(0, 100000000));
  c->add_option("--seed", o.params.selection.seed, "Seed of the random draws")->default_val(1);
  c->add_option("--threads", o.params.threads, "Worker threads (0 = all cores); results do not depend on it")
      ->default_val(0)
      ->check(CLI::Range(0, 4096));
  c->add_option(
       "--mass", o.mass,
       "Object mass (kg; default: the map's object_mass, the mass its friction_load assumed, else 0.2)")
      ->check(positive());
  c->add_option("--friction", o.friction, "Coulomb friction mu (default: the map's friction)")
      ->check(at_least(0));
  // The protocol's options: name, help, unit, default and range from the PhysicsParams table.
  add_field_options(c, p, physics_param_fields(), physics_flags());
  c->add_flag("--record", o.params.record_all,
              "Write OUT/records/trial_<n>.json (trajectory) for every trial");
  c->add_option("--record-trial", o.record_trial, "Write the trajectory of trial N only")->check(at_least(0));
  c->add_option("--record-stride", o.params.record_stride, "Record every this many steps")
      ->default_val(10)
      ->check(CLI::Range(1, 1000000));
  add_output_flags(
      c, o.json, o.quiet,
      "Print summary.json instead of the text summary (docs/schemas/validation-summary.schema.json)");
  return c;
}

namespace {

std::string rate_text(const RateStats& r) {
  return r.rate() ? fmt::format("{}/{} = {:.3f}", r.successes, r.trials, *r.rate())
                  : fmt::format("{}/{}", r.successes, r.trials);
}

}  // namespace

int run_validate(ValidateOptions options) {
  protect_input(options.map);
  const GraspMap map = read_map(options.map);
  if (map.cells.empty()) throw Error(options.map + ": the map has no graspable cells: nothing to validate");

  ValidationInfo info;
  info.map_file = options.map;
  auto warn = [&](const std::string& w) {
    info.warnings.push_back(w);
    std::cerr << "graspmap: warning: " << w << "\n";
  };

  // Gripper: the map's own, or the one given (which should be the same).
  GripperModel gripper;
  if (options.gripper.empty()) {
    if (map.gripper_yaml.empty())
      throw Error(options.map + ": no gripper_yaml stored in the map: pass --gripper");
    gripper = parse_gripper(map.gripper_yaml, options.map + " (gripper_yaml)");
  } else {
    const std::string gripper_file = resolve_gripper(options.gripper);
    protect_input(gripper_file);
    gripper = load_gripper(gripper_file);
    if (gripper.yaml_text != map.gripper_yaml)
      warn(fmt::format("gripper '{}' ({}) differs from the gripper the map was built with ('{}')",
                       gripper.name, options.gripper, map.gripper_name));
  }
  info.gripper_name = gripper.name;

  // Object file and its fingerprint.
  if (options.object.empty()) {
    if (map.input_file.empty() || !fs::exists(map.input_file))
      throw Error(
          fmt::format("--object: not given, and the map's input file '{}' does not exist", map.input_file));
    options.object = map.input_file;
  }
  if (!fs::is_regular_file(options.object))
    throw Error(fmt::format("{}: object file does not exist (--object)", options.object));
  protect_input(options.object);
  info.object_file = options.object;
  info.object_hash = file_fnv1a64(options.object);
  if (info.object_hash != map.input_hash)
    warn(fmt::format(
        "{}: FNV-1a {} differs from the map's input hash {} ({}): not the file the map was built from?",
        options.object, info.object_hash, map.input_hash, map.input_file));

  // Collision geometry in the map's object frame.
  CollisionModelParams model;
  model.hulls = options.collision;
  model.object_hull = options.object_hull;
  model.cloud_model = options.cloud_model;
  model.concavity = options.concavity;
  model.piece_depth = options.piece_depth;
  model.sphere_radius = options.sphere_radius;
  model.segment = options.segment;
  const ObjectGeometry geometry = object_collision_geometry(options.object, map, model);
  if (options.collision.empty() && !options.object_hull && options.cloud_model == "spheres")
    options.params.physics.sphere_radius = options.sphere_radius;
  info.geometry = geometry.source;

  PhysicsParams& physics = options.params.physics;
  // Given (NaN included, which PhysicsParams' check then refuses) unless left at the -1 default.
  if (options.friction != -1) physics.friction = options.friction;
  if (options.mass != -1) physics.object_mass = options.mass;
  if (!use_map_physics(map, physics, options.friction != -1, options.mass != -1))
    warn(fmt::format("{}: no friction parameter stored; using mu = {}", options.map, physics.friction));
  if (options.record_trial >= 0) options.params.record_trial = std::size_t(options.record_trial);

  const fs::path out(options.output);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out))
    throw Error(fmt::format("{}: cannot create the output folder (-o): {}", options.output,
                            ec ? ec.message() : "exists and is not a folder"));
  check_validation_outputs(options.output);  // before the trials: a bad -o fails at once

  // The table: the map's support plane (object frame) unless --no-table.
  TableInfo& table = info.table;
  if (options.no_table) {
    table.note = "--no-table";
  } else if (!map.support) {
    table.note = "the map has no support plane";  // printed and stored, not a warning
  } else {
    table.used = true;
    table.note = "the map's support plane";
    table.plane = map.support;
  }
  const PhysicsTrial trial(geometry, gripper, physics, table.plane);
  physics = trial.params();  // the drive resolved from the gripper: stored as used
  if (table.used) {
    const Eigen::Isometry3d& settled = trial.settled_pose();
    table.settle_shift = settled.translation().norm();
    table.settle_rotation = Eigen::AngleAxisd(settled.linear()).angle();
    if (table.settle_shift > 0.005 || table.settle_rotation > 0.05)
      warn(fmt::format(
          "the object does not rest where the map has it: it moved {:.1f} mm and turned {:.1f} deg "
          "while settling on the table",
          1000 * table.settle_shift, table.settle_rotation * 180 / M_PI));
  }
  ValidationRun run;
  {
    ProgressBar bar(!options.quiet);
    const bool recording = options.params.record_all || options.params.record_trial;
    run = run_validation(map, physics_trial_factory(trial), options.params,
                         recording ? trial_record_writer(map, (out / "records").string()) : TrialRecordFn{},
                         bar.callback());
  }
  write_validation_outputs(map, run, options.params, info, options.output);

  if (options.json) {
    std::cout << validation_summary_json(map, run, options.params, info);
    return 0;
  }
  const ValidationSummary& s = run.summary;
  fmt::print("graspmap validate: {} trials on {} ({} cells), gripper {}, mu {}\n", s.all.trials, options.map,
             map.cells.size(), gripper.name, physics.friction);
  fmt::print("object {}; {}; table: {}; drive {} N per finger at {} m/s\n", options.object, geometry.source,
             table_text(table), physics.finger_force, physics.close_speed);
  fmt::print("feasible {}, successes {}: success rate {} of all trials, {} of feasible\n", s.all.feasible,
             s.all.successes, s.all.rate() ? fmt::format("{:.3f}", *s.all.rate()) : "n/a",
             s.all.feasible_rate() ? fmt::format("{:.3f}", *s.all.feasible_rate()) : "n/a");
  std::string outcomes;
  for (const auto& [name, count] : s.outcomes)
    if (count > 0) outcomes += fmt::format(" {} {};", name, count);
  fmt::print("outcomes:{}\n", outcomes);
  std::string aucs;
  for (const MeasureAuc& a : s.auc)
    if (a.auc)
      aucs += fmt::format(" {} {:.3f}{};", measure_names()[a.measure], *a.auc,
                          a.higher_is_better ? "" : " (lower is better)");
  fmt::print("ROC AUC (feasible trials):{}\n", aucs.empty() ? " n/a (one class empty)" : aucs);
  fmt::print("success by grade decile:");
  for (int d = 0; d < 10; ++d)
    if (s.deciles[std::size_t(d)].trials > 0)
      fmt::print(" [{:.1f},{:.1f}{} {};", d / 10.0, (d + 1) / 10.0, d == 9 ? "]" : ")",
                 rate_text(s.deciles[std::size_t(d)]));
  const auto estimate = [](const std::optional<double>& v) {
    return v ? fmt::format("{:.3f}", *v) : std::string("n/a");
  };
  fmt::print(
      "\ntop 10% cells ({}): estimated success {} (feasible {}; top-k and sampled trials {}); top-k: {}\n",
      s.top10_percent_cells, estimate(s.top10_success_estimate), estimate(s.top10_feasible_estimate),
      rate_text(s.top10_percent), rate_text(s.top_k));
  fmt::print("wall time {:.2f} s, {:.2f} trials/s\n", run.wall_time, run.trials_per_second);
  fmt::print("written: {0}/trials.csv {0}/trials.json {0}/summary.json {0}/report.html\n", options.output);
  return 0;
}

}  // namespace graspmap::cli
