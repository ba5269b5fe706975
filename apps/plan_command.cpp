// `graspmap plan`: parse the options, read the scene, call the Planner, print and write its result.
#include "plan_command.hpp"

#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <iostream>

#include "commands.hpp"
#include "field_option.hpp"
#include "graspmap/atomic_file.hpp"
#include "graspmap/cloud_io.hpp"
#include "graspmap/error.hpp"
#include "graspmap/gripper_io.hpp"
#include "graspmap/map_io.hpp"
#include "number_checks.hpp"
#include "output_flags.hpp"
#include "parameter_flags.hpp"
#include "plan_formats.hpp"
#include "plan_output.hpp"
#include "pose_option.hpp"
#include "progress_bar.hpp"
#include "shipped_grippers.hpp"

namespace graspmap::cli {

namespace {
constexpr double kDegree = 3.14159265358979323846 / 180.0;
}  // namespace

CLI::App* add_plan_command(CLI::App& app, PlanOptions& o) {
  auto* c = app.add_subcommand(
      "plan",
      "Grasps on the object of a table scene: table plane, clusters, the object's map, the table and "
      "the other clusters as obstacles, ranked and diverse (docs/planning.md)");
  c->add_option("SCENE", o.scene,
                "Depth capture of a table scene (.pcd .ply .xyz .txt .pts), camera frame, metres")
      ->required();
  auto* gripper = c->add_option("--gripper,-g", o.gripper,
                                "Gripper YAML, or the name of a shipped one (robotiq-2f85, franka-hand, "
                                "radial-3f); with --map, the map's own")
                      ->default_val("robotiq-2f85");
  c->add_option("--output,-o", o.output,
                "Grasps file to write: the plan as JSON (docs/schemas/plan.schema.json), or as --format says")
      ->default_val("grasps.json");
  c->add_option(
       "--format", o.format,
       "Format of the -o file: json (the plan), csv (a row per grasp), graspnet (graspnetAPI GraspGroup "
       ".npy), moveit (moveit_msgs/Grasp list; YAML for a .yaml/.yml file, else JSON), gpd (gpd_ros "
       "GraspConfigList JSON); docs/conventions.md")
      ->default_val("json")
      ->check(CLI::IsMember(plan_format_names()));
  c->add_option("--camera-pose", o.camera_pose,
                "world_from_camera as x,y,z,qx,qy,qz,qw (position, then a unit quaternion in x,y,z,w order) "
                "or a file holding a 4x4 matrix; default identity: the world frame is the camera's");
  auto* map = c->add_option("--map", o.map,
                            "A precomputed map of the object (compute's .h5): plan from it, placed by "
                            "--object-pose, instead of building one (docs/planning.md)");
  auto* object_pose = c->add_option(
      "--object-pose", o.object_pose,
      "With --map: world_from_model, the pose of the map's input frame (the model file's) in the world, "
      "as x,y,z,qx,qy,qz,qw or a 4x4 matrix file");
  map->needs(object_pose)->excludes(gripper);
  object_pose->needs(map);
  auto* pick = c->add_option("--pick", o.pick, "Plan for the cluster nearest this point x,y,z (world frame)");
  auto* cluster = c->add_option("--cluster", o.cluster, "Plan for the cluster of this id (as printed)")
                      ->check(CLI::Range(0, 1 << 30));
  auto* all = c->add_flag("--all", o.all,
                          "Plan for every cluster on the table; the output groups the grasps by cluster id");
  all->excludes(map)->excludes(pick)->excludes(cluster);
  c->add_option("--viewpoint", o.viewpoint,
                "Sensor position x,y,z (camera frame; default the file's VIEWPOINT, else the camera origin)");
  c->add_option("--approach-dir", o.approach_dir,
                "Keep grasps approaching along this direction x,y,z (world frame; 0,0,-1 = top-down)");
  c->add_option("--approach-cone", o.approach_cone_deg,
                "Largest angle between a grasp's approach and --approach-dir (degrees)")
      ->default_val(o.approach_cone_deg)
      ->check(number_check("within [0, 180]", [](double v) { return v >= 0 && v <= 180; }));
  c->add_option("--min-angle", o.min_angle_deg,
                "Non-maximum suppression: orientation difference under which two grasps may be one (degrees)")
      ->default_val(o.min_angle_deg)
      ->check(number_check("within [0, 180]", [](double v) { return v >= 0 && v <= 180; }));
  c->add_flag("--avoid-unobserved", o.params.avoid_unobserved,
              "Treat the space the camera did not see (behind the seen surfaces, outside the view) as an "
              "obstacle: for the palm and its approach corridor everywhere, for the fingers beyond "
              "--unobserved-margin of the object (docs/planning.md)");
  add_field_options(c, o.params, plan_param_fields(), plan_flags());
  add_field_options(c, o.params.map, map_param_fields(), map_flags());
  add_field_options(c, o.params.map.simulation, simulation_param_fields(), simulation_flags());
  c->add_option("--min-cluster-points", o.params.segmentation.min_cluster_points,
                "Smaller clusters are ignored")
      ->default_val(o.params.segmentation.min_cluster_points)
      ->check(CLI::Range(1, 1 << 30));
  c->add_option("--frame-id", o.params.frame_id, "Name of the world frame in the output")
      ->default_val("world");
  RegionParams& regions = o.params.regions;
  c->add_flag(
      "--regions", regions.enabled,
      "Also output the pose regions: the connected sets of the map's cells that meet the constraints, "
      "with their bounds, grades and graded samples (docs/planning.md)");
  c->add_option("--region-connectivity", regions.connectivity,
                "Pose regions: voxel neighbours in position, 6 (faces) or 26 (faces, edges, corners)")
      ->default_val(regions.connectivity)
      ->check(CLI::IsMember({6, 26}));
  c->add_option("--region-samples", regions.samples,
                "Pose regions: continuous wrist poses drawn from each region reported and graded by the pose "
                "evaluator")
      ->default_val(regions.samples)
      ->check(CLI::Range(0, 1 << 20));
  c->add_option("--region-seed", regions.seed, "Pose regions: the samples' seed")->default_val(regions.seed);
  c->add_option(
       "--region-min-grade", regions.min_grade,
       "Pose regions: only cells of at least this grade form them, and only samples of at least this grade "
       "count as accepted")
      ->default_val(regions.min_grade)
      ->check(number_check("within [0, 1]", [](double v) { return v >= 0 && v <= 1; }));
  c->add_option("--max-regions", regions.max_regions,
                "Pose regions: how many to report, largest first (0 = all)")
      ->default_val(regions.max_regions)
      ->check(CLI::Range(0, 1 << 30));
  add_output_flags(c, o.json, o.quiet, "Print the plan as JSON (docs/schemas/plan.schema.json)");
  return c;
}

int run_plan(PlanOptions o) {
  PlanParams& p = o.params;
  p.approach_cone = o.approach_cone_deg * kDegree;
  p.min_angle = o.min_angle_deg * kDegree;
  if (o.cluster >= 0) p.cluster = o.cluster;
  if (!o.pick.empty()) p.pick = parse_vector3(o.pick, "--pick");
  if (!o.viewpoint.empty()) p.viewpoint = parse_vector3(o.viewpoint, "--viewpoint");
  if (!o.approach_dir.empty()) {
    p.approach_direction = parse_vector3(o.approach_dir, "--approach-dir");
    if (!(p.approach_direction->norm() > 0)) throw Error("--approach-dir: must be a non-zero vector");
  }
  const Eigen::Isometry3d world_from_camera = o.camera_pose.empty()
                                                  ? Eigen::Isometry3d::Identity()
                                                  : parse_pose_option(o.camera_pose, "--camera-pose");
  std::optional<Eigen::Isometry3d> world_from_model;
  if (!o.object_pose.empty()) world_from_model = parse_pose_option(o.object_pose, "--object-pose");
  const std::string gripper_file = o.map.empty() ? resolve_gripper(o.gripper) : o.map;
  for (const std::string& input : {o.scene, gripper_file}) protect_input(input);
  check_output_path(o.output);  // before the work: a bad -o fails at once
  std::optional<GraspMap> object_map;
  if (!o.map.empty()) object_map = read_map(o.map);
  const Planner planner(object_map ? parse_gripper(object_map->gripper_yaml, o.map + " (its gripper)")
                                   : load_gripper(gripper_file),
                        p);
  ProgressBar bar(!o.quiet);  // one bar for every stage: reading, segmentation, normals, candidates, ...
  const Cloud scene = read_cloud(o.scene, bar.callback());
  const auto warn = [](const std::string& w) {
    std::cerr << "graspmap: warning: " << with_option_names(w) << "\n";
  };
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<PlanResult> results;
  if (o.all)
    results = planner.plan_all(scene, world_from_camera, bar.callback(), warn);
  else if (object_map)
    results.push_back(planner.plan_with_map(scene, world_from_camera, *object_map, *world_from_model));
  else
    results.push_back(planner.plan(scene, world_from_camera, bar.callback(), warn));
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bar.finish();
  std::vector<const PlanResult*> plans;
  for (PlanResult& r : results) {
    r.hint = with_option_names(r.hint);
    plans.push_back(&r);
  }
  const std::string& gripper_name = planner.gripper().name;
  const nlohmann::json j = o.all ? plan_all_json(results, results.front(), o.scene, gripper_name, total)
                                 : plan_json(results.front(), o.scene, gripper_name);
  write_file_atomically(o.output, o.format == "json" ? j.dump(2) + "\n"
                                                     : plan_grasps_file(o.format, plans, planner.gripper(),
                                                                        planner.params(), o.output));
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  fmt::print("graspmap plan: {} ({} points) with {}\n", o.scene, results.front().scene_points, gripper_name);
  if (!o.all) {
    print_clusters(results.front());
    print_plan_text(results.front());
  } else {
    PlanResult scene_only = results.front();
    scene_only.chosen = -1;
    print_clusters(scene_only);
    for (const PlanResult& r : results) {
      fmt::print("cluster {}:\n", r.chosen);
      print_plan_text(r);
    }
  }
  fmt::print("grasps written to {}\n", o.output);
  return 0;
}

}  // namespace graspmap::cli
