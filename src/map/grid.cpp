// The map's grid (include/graspmap/grid.hpp). Construction rule (docs/map-format.md, "Grid"):
//   lo = bounds.min - margin, hi = bounds.max + margin (every axis)
//   dims[a] = max(1, ceil((hi[a] - lo[a]) / resolution - 1e-9))
//   origin = lo + resolution / 2          (centre of voxel (0,0,0))
// so the voxels tile [lo, lo + dims * resolution] and cover the grown box, overshooting hi by
// less than one voxel side. The 1e-9 slack keeps an extent that is an exact multiple of the
// resolution from gaining a voxel to rounding.
#include "graspmap/grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include "graspmap/error.hpp"
#include "graspmap/so3_grid.hpp"

namespace graspmap {
namespace {

std::string fmt_g(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string fmt_shortest(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  // Prefer the shortest representation that round-trips.
  for (int p = 1; p <= 17; ++p) {
    char tmp[64];
    std::snprintf(tmp, sizeof tmp, "%.*g", p, v);
    if (std::strtod(tmp, nullptr) == v) return tmp;
  }
  return buf;
}

/// The object's size for a grid that is too large, with a units hint when it is implausible for a
/// graspable object (docs/conventions.md: lengths in metres).
std::string size_hint(const Eigen::AlignedBox3d& bounds) {
  const double across = bounds.sizes().maxCoeff();
  std::string hint = " (the object is " + fmt_g(across) + " m across";
  if (across > 10) hint += ": is the file in millimetres? graspmap reads metres";
  return hint + ")";
}

}  // namespace

std::optional<std::int64_t> checked_cell_count(const Eigen::Vector3i& dims, std::int64_t orientations) {
  if ((dims.array() < 0).any() || orientations < 0) return std::nullopt;
  std::int64_t n = orientations;
  for (int a = 0; a < 3; ++a)
    if (__builtin_mul_overflow(n, std::int64_t(dims[a]), &n)) return std::nullopt;
  return n;
}

void GridSpec::overflow(const char* what) const {
  throw Error("GridSpec: " + std::string(what) + " is undefined on a grid of " + std::to_string(dims.x()) +
              " x " + std::to_string(dims.y()) + " x " + std::to_string(dims.z()) + " voxels x " +
              std::to_string(orientation_count) +
              " orientations (a negative or zero size, or a product past 64-bit integers)");
}

std::int64_t GridSpec::voxel_count() const {
  const auto n = checked_cell_count(dims, 1);
  if (!n) overflow("voxel_count");
  return *n;
}

std::int64_t GridSpec::cell_count() const {
  const auto n = checked_cell_count(dims, orientation_count);
  if (!n) overflow("cell_count");
  return *n;
}

Eigen::Vector3i GridSpec::voxel_coords(std::int64_t index) const {
  const std::int64_t nx = dims.x(), ny = dims.y();
  if (nx <= 0 || ny <= 0) overflow("voxel_coords");
  const std::int64_t x = index % nx;
  const std::int64_t rest = index / nx;
  const std::int64_t y = rest % ny;
  const std::int64_t z = rest / ny;
  return Eigen::Vector3i(int(x), int(y), int(z));
}

Eigen::Vector3d GridSpec::voxel_center(std::int64_t index) const {
  return origin + resolution * voxel_coords(index).cast<double>();
}

GridSpec make_grid(const Eigen::AlignedBox3d& bounds, double margin, double resolution, int orientation_count,
                   std::int64_t max_cells) {
  if (!std::isfinite(resolution) || resolution <= 0)
    throw Error("MapParams::resolution: must be > 0, got " + fmt_shortest(resolution));
  if (!is_valid_orientation_count(orientation_count))
    throw Error(
        "MapParams::orientations: must be 72 * 8^l, or that plus the axis-aligned rotations: one of " +
        valid_orientation_counts() + "; got " + std::to_string(orientation_count));
  if (!std::isfinite(margin) || margin < 0)
    throw Error("grid margin (gripper reach): must be >= 0, got " + fmt_shortest(margin));
  if (bounds.isEmpty() || !bounds.min().allFinite() || !bounds.max().allFinite())
    throw Error("grid: the object's bounding box is empty or not finite");

  const Eigen::Vector3d lo = bounds.min().array() - margin;
  const Eigen::Vector3d hi = bounds.max().array() + margin;
  double voxels[3];
  double total = orientation_count;
  for (int a = 0; a < 3; ++a) {
    voxels[a] = std::max(1.0, std::ceil((hi[a] - lo[a]) / resolution - 1e-9));
    total *= voxels[a];
  }
  max_cells = std::min(max_cells, kMaxGridCells);
  if (!(total <= double(max_cells)))
    throw Error("grid of " + fmt_g(total) + " cells exceeds the limit of " + fmt_g(double(max_cells)) +
                " cells; raise MapParams::resolution (now " + fmt_shortest(resolution) +
                " m) or lower MapParams::orientations" + size_hint(bounds));

  for (int a = 0; a < 3; ++a)
    if (voxels[a] > double(std::numeric_limits<int>::max()))
      throw Error("grid of " + fmt_g(voxels[a]) + " voxels along " + "xyz"[a] +
                  " exceeds the limit; raise MapParams::resolution (now " + fmt_shortest(resolution) + " m)");

  GridSpec g;
  g.resolution = resolution;
  g.orientation_count = orientation_count;
  g.dims = Eigen::Vector3i(int(voxels[0]), int(voxels[1]), int(voxels[2]));
  g.origin = lo.array() + resolution / 2;
  return g;
}

}  // namespace graspmap
