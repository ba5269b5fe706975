#pragma once
// Checks of a cloud before it becomes an object model: its shape (one point, a line, a plane,
// an extent absurd for a graspable object, float32 precision lost far from the origin) and
// whether a viewpoint can be a sensor's. Private to the library.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "graspmap/object_model.hpp"

namespace graspmap {

/// True when `q` lies inside the convex hull of `points` (of an evenly strided subset of at most
/// 20000 of them, which lies inside the whole hull), or, when that hull is degenerate (flat or
/// collinear points), inside the points' bounding box. Deterministic.
bool inside_hull(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& q);

/// Throws graspmap::Error "<source>: <why>" for points that coincide or lie on a line, whose
/// extent is outside [params.min_extent, params.max_extent] (with a units hint) or whose float32
/// coordinates have lost the shape (params.max_float32_step); appends a warning for points in a
/// plane unless `single_view`. The points must be finite.
void check_shape(const std::vector<Eigen::Vector3d>& points, const ObjectParams& params, bool single_view,
                 const std::string& source, std::vector<std::string>& warnings);

/// The warning for a viewpoint inside the hull (inside_hull), naming `source`.
std::string inner_viewpoint_warning(const std::string& source, const Eigen::Vector3d& viewpoint);

}  // namespace graspmap
