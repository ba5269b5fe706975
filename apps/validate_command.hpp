#pragma once
// `graspmap validate`: physics trials of a map's cells (docs/validation.md, docs/cli.md).
#include <string>

#include "graspmap/validation.hpp"

namespace CLI {
class App;
}

namespace graspmap::cli {

struct ValidateOptions {
  std::string map;
  std::string object;        ///< default: the map's input file
  std::string gripper;       ///< default: the gripper YAML stored in the map
  std::string collision;     ///< folder of convex hull meshes; empty = a model of the points
  bool object_hull = false;  ///< one convex hull of the object mesh's vertices instead
  std::string output = "validation";
  std::string cloud_model = "pieces";  ///< without --collision: "pieces" or "spheres"
  double concavity = 0.005;            ///< m, convex pieces: how far a piece may reach outside the points
  double piece_depth = 0.03;           ///< m, convex pieces: inward depth of the points' copies (at most)
  double sphere_radius = 0.004;        ///< m, the sphere approximation (--cloud-model spheres)
  bool no_table = false;               ///< free-floating trials even when the map has a support
  bool segment = false;                ///< segment a scene cloud before building spheres
  double mass = -1;      ///< -1 (not given): the map's object_mass parameter, else PhysicsParams' 0.2
  double friction = -1;  ///< -1 (not given): the map's friction parameter
  ValidationParams params;
  bool quiet = false;
  bool json = false;
  int record_trial = -1;
};

/// Registers the subcommand and its options on `app`.
CLI::App* add_validate_command(CLI::App& app, ValidateOptions& options);

int run_validate(ValidateOptions options);

}  // namespace graspmap::cli
