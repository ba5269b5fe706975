#pragma once
// A graspability map: the graspable cells of a grid with every measure, plus the metadata that
// makes it reproducible. Files: map_io.hpp (HDF5, docs/map-format.md).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "graspmap/grid.hpp"
#include "graspmap/measures.hpp"
#include "graspmap/support.hpp"

namespace graspmap {

/// Which generator chose the cells a map evaluated (map_builder.hpp).
enum class ScanMethod {
  Surface,  ///< only cells reached by putting a finger pad on the surface (the default)
  Volume,   ///< every cell of the grid: the exhaustive baseline
};

/// How much of the object the map's cloud showed (docs/observation.md).
enum class Observation {
  Unknown,      ///< read from a map written before the flags existed
  Complete,     ///< no viewpoint: the cloud is taken as the whole object, flags not computed
  SingleView,   ///< a viewpoint was known and the cells' unobserved flags were computed
  NotComputed,  ///< a viewpoint, but the flags were switched off
};

/// One graspable cell.
struct MapCell {
  std::int64_t cell_id = 0;                            ///< voxel_index * orientation_count + orientation
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< wrist origin, object frame
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  ///< wrist orientation, object frame
  MeasureValues measures{};
  std::vector<int> finger_support;   ///< points in each finger's patch (0: no contact)
  std::vector<float> finger_travel;  ///< travel used by each finger (m)
  /// Bit i set: finger i's closing path runs through space the sensor did not observe (behind
  /// the visible surface or outside the field of view; fingers from the 8th on share bit 7).
  /// 0 = every path observed, or flags not computed (GraspMap::observation != SingleView).
  std::uint8_t unobserved = 0;
};

struct MapCounts {
  std::int64_t cells_in_grid = 0;
  std::int64_t cells_evaluated = 0;
  std::int64_t cells_collision_free = 0;
  std::int64_t cells_graspable = 0;
};

/// What became of the cells build_map evaluated, by reason: the first collision found (support,
/// object, obstacle points), too few touching fingers, or the first acceptance test failed
/// (AcceptanceParams, in its order). Kept in memory only (not stored in map files: a map read
/// from a file has zeros). The counts add up to MapCounts::cells_evaluated, except that
/// collision_support also counts the surface scan's candidates whose open gripper meets the support:
/// the evaluator's first test, which the scan applies itself, before simulating (docs/map-builder.md).
struct OutcomeCounts {
  std::int64_t collision_support = 0;
  std::int64_t collision_object = 0;
  std::int64_t collision_obstacle = 0;
  std::int64_t too_few_contacts = 0;
  std::int64_t rejected_support = 0;
  std::int64_t rejected_friction_cone = 0;
  std::int64_t rejected_centroid_distance = 0;
  std::int64_t rejected_push = 0;
  std::int64_t rejected_friction_load = 0;
  std::int64_t graspable = 0;
  OutcomeCounts& operator+=(const OutcomeCounts& o);
};

struct GraspMap {
  GridSpec grid;
  std::vector<MapCell> cells;  ///< sorted by cell_id
  MapCounts counts;
  OutcomeCounts outcomes;  ///< why evaluated cells were not kept (in memory only)
  ScanMethod method = ScanMethod::Surface;
  std::string version;  ///< graspmap version that wrote it
  std::string gripper_name;
  std::string gripper_yaml;
  std::string input_file;
  std::string input_hash;  ///< FNV-1a 64-bit of the input file's bytes, hex
  Eigen::Matrix4d input_from_object = Eigen::Matrix4d::Identity();
  std::size_t object_points = 0;
  double object_radius = 0;
  GradeWeights weights;
  std::map<std::string, double> timings;     ///< seconds, by stage
  std::map<std::string, double> parameters;  ///< numeric run parameters (friction, threads...)
  int finger_count = 0;
  Observation observation = Observation::Unknown;
  std::optional<Eigen::Vector3d> viewpoint;  ///< sensor position, object frame (SingleView)
  /// The plane the object rests on (object frame), which every cell clears; none = no support.
  std::optional<SupportPlane> support;
};

}  // namespace graspmap
