// `graspmap plan`: parse the options, read the scene, call the Planner, print and write its result.
#include "plan_command.hpp"

#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>

#include "commands.hpp"
#include "field_option.hpp"
#include "graspmap/atomic_file.hpp"
#include "graspmap/cloud_io.hpp"
#include "graspmap/error.hpp"
#include "graspmap/gripper_io.hpp"
#include "number_checks.hpp"
#include "output_flags.hpp"
#include "parameter_flags.hpp"
#include "plan_output.hpp"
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
  c->add_option("--gripper,-g", o.gripper,
                "Gripper YAML, or the name of a shipped one (robotiq-2f85, franka-hand, radial-3f)")
      ->default_val("robotiq-2f85");
  c->add_option("--output,-o", o.output, "Grasps file to write (JSON, docs/schemas/plan.schema.json)")
      ->default_val("grasps.json");
  c->add_option("--camera-pose", o.camera_pose,
                "world_from_camera as x,y,z,qx,qy,qz,qw (position, then a unit quaternion in x,y,z,w order; "
                "default identity: the world frame is the camera's)");
  c->add_option("--pick", o.pick, "Plan for the cluster nearest this point x,y,z (world frame)");
  c->add_option("--cluster", o.cluster, "Plan for the cluster of this id (as printed)")
      ->check(CLI::Range(0, 1 << 30));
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
  add_field_options(c, o.params, plan_param_fields(), plan_flags());
  add_field_options(c, o.params.map, map_param_fields(), map_flags());
  add_field_options(c, o.params.map.simulation, simulation_param_fields(), simulation_flags());
  c->add_option("--min-cluster-points", o.params.segmentation.min_cluster_points,
                "Smaller clusters are ignored")
      ->default_val(o.params.segmentation.min_cluster_points)
      ->check(CLI::Range(1, 1 << 30));
  c->add_option("--frame-id", o.params.frame_id, "Name of the world frame in the output")
      ->default_val("world");
  add_output_flags(c, o.json, o.quiet, "Print the plan as JSON (docs/schemas/plan.schema.json)");
  return c;
}

Eigen::Isometry3d parse_camera_pose(const std::string& text) {
  const std::vector<double> v = parse_numbers(text, 7, "--camera-pose", "x,y,z,qx,qy,qz,qw");
  const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);  // Eigen's constructor takes w first
  if (std::abs(q.norm() - 1) > 1e-6)
    throw Error(
        fmt::format("--camera-pose: the quaternion qx,qy,qz,qw must be unit, its norm is {:.9g}", q.norm()));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.normalized().toRotationMatrix();
  pose.translation() << v[0], v[1], v[2];
  return pose;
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
  const Eigen::Isometry3d world_from_camera =
      o.camera_pose.empty() ? Eigen::Isometry3d::Identity() : parse_camera_pose(o.camera_pose);
  const std::string gripper_file = resolve_gripper(o.gripper);
  for (const std::string& input : {o.scene, gripper_file}) protect_input(input);
  check_output_path(o.output);  // before the work: a bad -o fails at once
  const Planner planner(load_gripper(gripper_file), p);
  ProgressBar bar(!o.quiet);  // one bar for every stage: reading, segmentation, normals, candidates, ...
  const Cloud scene = read_cloud(o.scene, bar.callback());
  const auto warn = [](const std::string& w) {
    std::cerr << "graspmap: warning: " << with_option_names(w) << "\n";
  };
  PlanResult result = planner.plan(scene, world_from_camera, bar.callback(), warn);
  bar.finish();
  result.hint = with_option_names(result.hint);
  const nlohmann::json j = plan_json(result, o.scene, planner.gripper().name);
  write_file_atomically(o.output, j.dump(2) + "\n");
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  fmt::print("graspmap plan: {} ({} points) with {}\n", o.scene, result.scene_points, planner.gripper().name);
  print_clusters(result);
  print_plan_text(result);
  fmt::print("grasps written to {}\n", o.output);
  return 0;
}

}  // namespace graspmap::cli
