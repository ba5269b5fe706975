#pragma once
// `graspmap plan`: ranked, collision-free, diverse grasps on the object of a table scene
// (docs/planning.md, docs/cli.md).
#include <string>

#include "graspmap/planner.hpp"

namespace CLI {
class App;
}

namespace graspmap::cli {

struct PlanOptions {
  std::string scene;
  std::string gripper = "robotiq-2f85";
  std::string output = "grasps.json";
  std::string camera_pose;  ///< x,y,z,qx,qy,qz,qw; empty = identity
  std::string pick, viewpoint, approach_dir;
  int cluster = -1;  ///< -1: not given
  double approach_cone_deg = 180;
  double min_angle_deg = 20;
  PlanParams params;
  bool json = false;
  bool quiet = false;
};

/// Registers the subcommand and its options on `app`.
CLI::App* add_plan_command(CLI::App& app, PlanOptions& options);

/// world_from_camera from "x,y,z,qx,qy,qz,qw"; throws graspmap::Error naming --camera-pose for
/// anything but seven finite numbers with a unit quaternion (norm within 1e-6 of 1).
Eigen::Isometry3d parse_camera_pose(const std::string& text);

int run_plan(PlanOptions options);

}  // namespace graspmap::cli
