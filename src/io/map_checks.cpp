// The values a map file may hold (map_checks.hpp; docs/map-format.md).
#include "io/map_checks.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "graspmap/so3_grid.hpp"

namespace graspmap::map_checks {
namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string cell_label(const char* dataset, const MapCell& c) {
  return "dataset '/cells/" + std::string(dataset) + "': cell " + std::to_string(c.cell_id);
}

/// A quaternion (w, x, y, z) that is not finite and unit: why, else "".
std::string unit_problem(const Eigen::Quaterniond& q) {
  if (!q.coeffs().allFinite()) return "is not finite";
  const double norm = q.norm();
  if (!(std::abs(norm - 1) <= kUnitTolerance)) return "is not a unit quaternion (norm " + num(norm) + ")";
  return "";
}

/// What a measure may hold (docs/measures.md): NaN where documented as "not computed" (the
/// wrench measures without MeasureParams::wrench, epsilon_linf past its point budget) or absent
/// from older maps (push, friction_load); +inf only for friction_load (the weight cannot be
/// held); otherwise a finite value in [0, hi].
struct MeasureRange {
  bool nan_ok;
  bool inf_ok;
  double hi;
};

MeasureRange measure_range(int k) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  switch (k) {
    case kGrade:
    case kAlignmentMean:
    case kAlignmentMin:
    case kFrictionCone:
    case kPolygonArea:
    case kPolygonShape:
    case kSupport:
      return {false, false, 1};
    case kCentroidDistance:
      return {false, false, inf};
    case kForceClosure:
    case kIsotropy:
      return {true, false, 1};
    case kFrictionLoad:
      return {true, true, inf};
    default:  // epsilon_l1, epsilon_linf, gws_volume_l1, min_singular_value, push
      return {true, false, inf};
  }
}

}  // namespace

std::string grid_problem(const GridSpec& g) {
  if (!g.origin.allFinite()) return "attribute 'origin' on '/grid' is not finite";
  if (!std::isfinite(g.resolution) || !(g.resolution > 0))
    return "attribute 'resolution' on '/grid' must be > 0, got " + num(g.resolution);
  const std::string dims =
      std::to_string(g.dims.x()) + " x " + std::to_string(g.dims.y()) + " x " + std::to_string(g.dims.z());
  if ((g.dims.array() < 1).any()) return "attribute 'dims' on '/grid' must be >= 1 each, got " + dims;
  if (!is_valid_orientation_count(g.orientation_count))
    return "attribute 'orientation_count' on '/grid' must be one of " + valid_orientation_counts() +
           ", got " + std::to_string(g.orientation_count);
  const auto cells = checked_cell_count(g.dims, g.orientation_count);
  if (!cells || *cells > kMaxGridCells) {
    const double total = double(g.dims.x()) * double(g.dims.y()) * double(g.dims.z()) * g.orientation_count;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g", total);
    return "attribute 'dims' on '/grid': " + dims + " voxels x " + std::to_string(g.orientation_count) +
           " orientations = " + buf + " cells, more than the limit of 2^40 (1.1e+12) cells";
  }
  return "";
}

std::string orientation_problem(const Eigen::Quaterniond& q, int row) {
  const std::string why = unit_problem(q);
  return why.empty() ? "" : "dataset '/grid/orientations': row " + std::to_string(row) + " " + why;
}

std::string cell_problem(const MapCell& c, int finger_count) {
  if (!c.position.allFinite()) return cell_label("position", c) + " is not finite";
  if (const std::string why = unit_problem(c.rotation); !why.empty())
    return cell_label("quaternion", c) + " " + why;
  for (int k = 0; k < kMeasureCount; ++k) {
    const double v = c.measures[std::size_t(k)];
    const MeasureRange r = measure_range(k);
    const bool ok = std::isnan(v) ? r.nan_ok : std::isinf(v) ? r.inf_ok && v > 0 : v >= 0 && v <= r.hi;
    if (!ok) {
      const std::string range = r.hi == 1 ? "in [0, 1]" : ">= 0";
      return cell_label("measures", c) + ": '" + std::string(measure_names()[std::size_t(k)]) + "' must be " +
             (r.nan_ok ? "NaN (not computed) or " : "") + (r.inf_ok ? "inf or " : "") + "finite and " +
             range + ", got " + num(v);
    }
  }
  for (int support : c.finger_support)
    if (support < 0)
      return cell_label("finger_support", c) + " has a negative count (" + std::to_string(support) + ")";
  for (float travel : c.finger_travel)
    if (!std::isfinite(travel)) return cell_label("finger_travel", c) + " is not finite";
  if (finger_count < 8 && (c.unobserved >> finger_count) != 0)
    return cell_label("unobserved", c) +
           " has unobserved bits for fingers beyond finger_count = " + std::to_string(finger_count);
  return "";
}

std::string metadata_problem(const GraspMap& map) {
  if (!std::isfinite(map.object_radius) || map.object_radius < 0)
    return "attribute 'object_radius' on '/' must be finite and >= 0, got " + num(map.object_radius);
  const Eigen::Matrix4d& t = map.input_from_object;
  const Eigen::Matrix3d r = t.topLeftCorner<3, 3>();
  if (!t.allFinite() || t.row(3) != Eigen::RowVector4d(0, 0, 0, 1) ||
      !((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= kUnitTolerance) ||
      !(r.determinant() > 0))
    return "dataset '/metadata/input_from_object' is not a rigid transform (a finite rotation and "
           "translation "
           "over the row 0 0 0 1)";
  if (const std::string why = map.weights.problem(); !why.empty())
    return "dataset '/metadata/weights': " + why;
  const std::pair<const char*, std::int64_t> counts[] = {
      {"cells_in_grid", map.counts.cells_in_grid},
      {"cells_evaluated", map.counts.cells_evaluated},
      {"cells_collision_free", map.counts.cells_collision_free},
      {"cells_graspable", map.counts.cells_graspable}};
  for (const auto& [name, count] : counts)
    if (count < 0)
      return "attribute '" + std::string(name) + "' on '/metadata/counts' must be >= 0, got " +
             std::to_string(count);
  for (const auto& [name, seconds] : map.timings)
    if (!std::isfinite(seconds) || seconds < 0)
      return "attribute '" + name + "' on '/metadata/timings' must be finite and >= 0, got " + num(seconds);
  return "";
}

}  // namespace graspmap::map_checks
