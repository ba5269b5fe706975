#pragma once
// The values a map file may hold (docs/map-format.md, "Guarantees and validation"): read_map
// refuses a file, and write_map a map, with any other. Each function returns "" when the values
// are valid, else the problem, naming the dataset or attribute of the file that holds them.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "graspmap/map.hpp"

namespace graspmap::map_checks {

/// Quaternions are unit to within this (|‖q‖ - 1|): a float32 round trip stays far inside.
constexpr double kUnitTolerance = 1e-6;

/// /grid: a finite origin, a finite resolution > 0, dims >= 1, a valid orientation count, at
/// most kMaxGridCells cells (checked arithmetic).
std::string grid_problem(const GridSpec& g);

/// Row `row` of /grid/orientations (w, x, y, z): finite and unit.
std::string orientation_problem(const Eigen::Quaterniond& q, int row);

/// One cell's values: position finite, quaternion finite and unit, measures finite and in their
/// documented ranges (NaN only where "not computed", +inf only for friction_load), finger_support
/// >= 0, finger_travel finite, unobserved bits only for existing fingers.
std::string cell_problem(const MapCell& c, int finger_count);

/// /metadata: input_from_object a finite rigid transform, weights finite and >= 0 with a finite
/// sum, counts >= 0, timings finite and >= 0; the root's object_radius finite and >= 0.
std::string metadata_problem(const GraspMap& map);

}  // namespace graspmap::map_checks
