// Shape checks of a cloud (src/geometry/cloud_checks.hpp): thresholds in ObjectParams.
#include "geometry/cloud_checks.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/messages.hpp"
#include "common/parameter_check.hpp"
#include "geometry/convex_solid.hpp"
#include "geometry/point_stats.hpp"

namespace graspmap {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

std::string with_source(const std::string& source, const std::string& what) {
  return source.empty() ? what : source + ": " + what;
}

/// True when every coordinate is exactly a float32 value: the cloud was stored as float32.
bool float32_exact(const std::vector<Eigen::Vector3d>& points) {
  return std::all_of(points.begin(), points.end(), [](const Eigen::Vector3d& p) {
    return double(float(p.x())) == p.x() && double(float(p.y())) == p.y() && double(float(p.z())) == p.z();
  });
}

}  // namespace

bool inside_hull(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& q) {
  if (points.empty()) return false;
  const std::size_t step = std::max<std::size_t>(1, points.size() / 20000);
  const Eigen::Vector3d& base = points.front();  // relative coordinates keep the hull precise
  std::vector<Eigen::Vector3d> subset;
  subset.reserve(points.size() / step + 1);
  for (std::size_t i = 0; i < points.size(); i += step) subset.push_back(points[i] - base);
  const Eigen::Vector3d v = q - base;
  ConvexSolid hull;
  if (!convex_solid(subset, hull)) {
    Eigen::AlignedBox3d box;
    for (const auto& p : subset) box.extend(p);
    return box.contains(v);
  }
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d n = (t[1] - t[0]).cross(t[2] - t[0]);
    if (n.dot(hull.centroid - t[0]) * n.dot(v - t[0]) < 0) return false;  // a face separates them
  }
  return true;
}

std::string inner_viewpoint_warning(const std::string& source, const Eigen::Vector3d& viewpoint) {
  return with_source(source, "the viewpoint (" + num(viewpoint.x()) + ", " + num(viewpoint.y()) + ", " +
                                 num(viewpoint.z()) +
                                 ") lies inside the points' convex hull, so it cannot be the sensor's (PCL "
                                 "writes VIEWPOINT 0 0 0 1 0 0 0 into every file): ignored, the cloud is "
                                 "taken as a complete object");
}

void check_shape(const std::vector<Eigen::Vector3d>& points, const ObjectParams& params, bool single_view,
                 const std::string& source, std::vector<std::string>& warnings) {
  require_parameter(params.min_extent >= 0 && std::isfinite(params.min_extent), "ObjectParams", "min_extent",
                    "finite and >= 0", params.min_extent);
  require_parameter(params.max_extent > params.min_extent, "ObjectParams", "max_extent",
                    "> min_extent (inf = off)", params.max_extent);
  require_parameter(params.flat_ratio >= 0 && params.flat_ratio < 1, "ObjectParams", "flat_ratio",
                    "within [0, 1)", params.flat_ratio);
  require_parameter(params.max_float32_step > 0, "ObjectParams", "max_float32_step", "> 0 (inf = off)",
                    params.max_float32_step);
  Eigen::AlignedBox3d box;
  for (const auto& p : points) box.extend(p);
  const double extent = box.sizes().maxCoeff();
  const Eigen::Vector3d& first = points.front();
  if (extent == 0)
    detail::fail(source, "all " + std::to_string(points.size()) + " points are the same point (" +
                             num(first.x()) + ", " + num(first.y()) + ", " + num(first.z()) +
                             "): nothing to grasp");
  const double reach = std::max(box.min().cwiseAbs().maxCoeff(), box.max().cwiseAbs().maxCoeff());
  const double float32_step = reach > 0 ? std::ldexp(1.0, std::ilogb(reach) - 23) : 0.0;
  if (float32_step > params.max_float32_step && float32_exact(points))
    detail::fail(source, "the points are float32 coordinates up to " + num(reach) +
                             " m from the origin (georeferenced?), where float32 keeps only steps of " +
                             num(float32_step) + " m (more than ObjectParams::max_float32_step = " +
                             num(params.max_float32_step) +
                             " m): the object's shape is lost; save the cloud relative to an origin near the "
                             "object, or as float64");
  if (extent > params.max_extent)
    detail::fail(source, "the points span " + num(extent) +
                             " m (more than ObjectParams::max_extent = " + num(params.max_extent) +
                             " m), too large for a graspable object: is the file in millimetres? graspmap "
                             "reads metres");
  if (extent < params.min_extent)
    detail::fail(source, "the points span only " + num(extent) +
                             " m (less than ObjectParams::min_extent = " + num(params.min_extent) +
                             " m), too small for a graspable object: is the file in kilometres? graspmap "
                             "reads metres");
  const PointStats stats = point_stats(points);
  const Eigen::Vector3d spread = stats.variances.cwiseMax(0.0).cwiseSqrt();  // decreasing
  const bool line = spread[1] <= params.flat_ratio * spread[0];
  const bool flat = spread[2] <= params.flat_ratio * spread[0];
  const std::string spreads = "principal standard deviations " + num(spread[0]) + ", " + num(spread[1]) +
                              ", " + num(spread[2]) + " m";
  if (line)
    detail::fail(source, "the points lie on a line (covariance rank 1: " + spreads +
                             "): a gripper cannot hold a line; is this the object's cloud?");
  if (flat && !single_view)
    warnings.push_back(with_source(
        source, "the points lie in a plane (covariance rank 2: " + spreads +
                    "): a whole object that flat has no sides for the fingers to close on, so its map is "
                    "likely empty (a single view of one face needs the sensor's viewpoint)"));
}

}  // namespace graspmap
