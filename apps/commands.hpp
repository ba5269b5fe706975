#pragma once
// The CLI's subcommands, called by main.cpp after argument parsing. Each returns the exit code;
// errors are thrown as graspmap::Error and reported by main.
#include <optional>
#include <string>

#include "graspmap/map_builder.hpp"
#include "graspmap/object_input.hpp"

namespace graspmap::cli {

struct ComputeOptions {
  std::string input;
  std::string gripper;
  std::string output = "map.h5";
  std::string weights_file;
  ObjectInputParams object;
  MapParams map;
  bool quiet = false;
  bool json = false;
};

struct ViewOptions {
  std::string map;
  std::string other_map;
  int k = 10;
  bool json = false;
};

int run_compute(const ComputeOptions& options);
int run_info(const ViewOptions& options);
int run_best(const ViewOptions& options);
int run_compare(const ViewOptions& options);
int run_quality(const std::string& contacts_file);

/// Resolves a gripper argument: a path, or the name of a shipped gripper ("franka-hand").
std::string resolve_gripper(const std::string& name_or_path);
/// Parses "x,y,z" (the --pick/--viewpoint syntax); throws graspmap::Error naming the option.
Eigen::Vector3d parse_vector3(const std::string& text, const std::string& option);

}  // namespace graspmap::cli
