#pragma once
// The CLI's subcommands, called by main.cpp after argument parsing. Each returns the exit code;
// errors are thrown as graspmap::Error and reported by main.
#include <optional>
#include <string>
#include <vector>

#include "graspmap/map_builder.hpp"
#include "graspmap/object_input.hpp"
#include "graspmap/sensor.hpp"

namespace graspmap::cli {

struct ComputeOptions {
  std::string input;
  std::string gripper;
  std::string output = "map.h5";
  std::string weights_file;
  std::string reference;  ///< --reference: use this map's object frame and grid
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
  bool quiet = false;          ///< accepted for symmetry: these commands show no progress
  bool observed_only = false;  ///< best: skip cells flagged unobserved
};

struct ScanCommandOptions {
  std::string mesh;
  std::string output = "view.pcd";
  std::string direction = "1,0,0";  ///< camera looks at the target from this direction
  std::string target;               ///< default: the mesh's bounding-box centre
  double distance = 0.6;            ///< camera distance from the target (m)
  int views = 0;                    ///< > 0: this many views spread on a sphere instead
  ScanOptions scan;
  bool ascii = false;
  bool json = false;   ///< print the views written as JSON (docs/schemas/scan.schema.json)
  bool quiet = false;  ///< no progress
};

int run_compute(const ComputeOptions& options);
int run_scan(const ScanCommandOptions& options);
int run_info(const ViewOptions& options);
int run_best(const ViewOptions& options);
int run_compare(const ViewOptions& options);
int run_quality(const std::string& contacts_file);

/// Parses `count` comma-separated finite numbers; throws graspmap::Error "<option>: expected
/// <form> (<count> numbers), got '<text>'" otherwise.
std::vector<double> parse_numbers(const std::string& text, std::size_t count, const std::string& option,
                                  const std::string& form);

/// Parses "x,y,z" (the --pick/--viewpoint syntax); throws graspmap::Error naming the option.
Eigen::Vector3d parse_vector3(const std::string& text, const std::string& option);

/// Parses the --support syntax (auto, none, z=H, plane=a,b,c,d) into `support`'s mode, height or
/// plane; throws graspmap::Error naming the option.
void parse_support(const std::string& text, SupportParams& support);

}  // namespace graspmap::cli
