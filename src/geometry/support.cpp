// The support plane: choosing it from the input (docs/map-builder.md, "Support").
#include <algorithm>
#include <cmath>
#include <limits>

#include "common/messages.hpp"
#include "common/parameter_check.hpp"
#include "geometry/point_stats.hpp"
#include "graspmap/support.hpp"

namespace graspmap {

SupportPlane SupportPlane::transformed(const Eigen::Isometry3d& b_from_a) const {
  // A point p_a on the plane maps to p_b = R p_a + t; normal_b = R normal, and
  // normal_b . p_b + offset_b = normal . p_a + offset  =>  offset_b = offset - normal_b . t.
  SupportPlane out;
  out.normal = b_from_a.linear() * normal;
  out.offset = offset - out.normal.dot(b_from_a.translation());
  return out;
}

namespace {

Eigen::Vector3d unit_direction(const Eigen::Vector3d& v, const char* field) {
  const double length = v.norm();
  if (!std::isfinite(length) || length < 1e-12)
    throw Error(std::string("SupportParams::") + field + ": must be a finite non-zero vector, got " +
                format_parameter(v.x()) + "," + format_parameter(v.y()) + "," + format_parameter(v.z()));
  return v / length;
}

// The plane normal . p + offset = 0 through the lowest point along `up`.
SupportPlane lowest_point_plane(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& up) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& p : points) lowest = std::min(lowest, up.dot(p));
  return {up, -lowest};
}

}  // namespace

std::optional<SupportPlane> choose_support(const Cloud& cloud, const SupportParams& params,
                                           const std::optional<SupportPlane>& table) {
  std::optional<SupportPlane> plane;
  switch (params.mode) {
    case SupportMode::None:
      return std::nullopt;
    case SupportMode::Height: {
      require_parameter(std::isfinite(params.height), "SupportParams", "height", "finite", params.height);
      const Eigen::Vector3d up = unit_direction(params.up, "up");
      plane = SupportPlane{up, -params.height};
      break;
    }
    case SupportMode::Plane: {
      const Eigen::Vector3d abc = params.plane.head<3>();
      const Eigen::Vector3d n = unit_direction(abc, "plane");
      require_parameter(std::isfinite(params.plane.w()), "SupportParams", "plane", "a finite d",
                        params.plane.w());
      plane = SupportPlane{n, params.plane.w() / abc.norm()};
      break;
    }
    case SupportMode::Auto: {
      const Eigen::Vector3d up = unit_direction(params.up, "up");
      if (table) return table;
      if (cloud.points.empty()) return std::nullopt;
      plane = lowest_point_plane(cloud.points, up);
      // A sensor below the lowest point could not have seen the object resting there: the
      // cloud is in a camera frame whose up is unknown.
      if (cloud.viewpoint && plane->height(*cloud.viewpoint) < 0) return std::nullopt;
      return plane;
    }
  }
  if (!cloud.points.empty()) {
    const Eigen::Vector3d centroid = point_stats(cloud.points).centroid;
    if (plane->height(centroid) < 0)
      detail::fail(cloud.source,
                   "the object's centroid lies " + format_parameter(-plane->height(centroid)) +
                       " m below the support plane: it cannot rest on it (check --support and --up)");
  }
  return plane;
}

}  // namespace graspmap
