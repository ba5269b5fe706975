#pragma once
// The map's grid: voxels over the object's bounding box grown by the gripper's reach, times the
// orientations of an SO(3) grid. A cell = (voxel, orientation); its canonical pose is the voxel
// centre with that orientation.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <vector>

namespace graspmap {

/// The most cells any grid may have (2^40 = 1.1e12): make_grid, map_grid and read_map refuse
/// larger grids, whatever a caller's own limit. It keeps every cell id, voxel index and their
/// products far inside int64 (2^63), and is beyond any grid a scan can evaluate (the surface scan
/// holds 4 bytes per voxel per thread).
constexpr std::int64_t kMaxGridCells = std::int64_t(1) << 40;

/// nx * ny * nz * orientations with checked (overflow-free) arithmetic: nullopt when a factor is
/// negative or the product does not fit in int64.
std::optional<std::int64_t> checked_cell_count(const Eigen::Vector3i& dims, std::int64_t orientations);

struct GridSpec {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< centre of voxel (0,0,0), object frame
  double resolution = 0.005;                         ///< voxel side (m)
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();    ///< voxels along x, y, z
  int orientation_count = 72;

  /// nx * ny * nz and that times orientation_count, in checked arithmetic: throw graspmap::Error
  /// for negative dims or a product past int64 (a grid from make_grid, map_grid or read_map has
  /// at most kMaxGridCells cells).
  std::int64_t voxel_count() const;
  std::int64_t cell_count() const;
  /// Linear voxel index: x fastest. Coordinates inside dims on a grid whose cell_count() fits
  /// cannot overflow; other products are checked (graspmap::Error).
  std::int64_t voxel_index(const Eigen::Vector3i& v) const {
    std::int64_t i = 0;
    if (__builtin_mul_overflow(std::int64_t(v.z()), std::int64_t(dims.y()), &i) ||
        __builtin_add_overflow(i, std::int64_t(v.y()), &i) ||
        __builtin_mul_overflow(i, std::int64_t(dims.x()), &i) ||
        __builtin_add_overflow(i, std::int64_t(v.x()), &i))
      overflow("voxel_index");
    return i;
  }
  Eigen::Vector3i voxel_coords(std::int64_t index) const;
  Eigen::Vector3d voxel_center(std::int64_t index) const;
  /// Cell id = voxel_index * orientation_count + orientation (checked as voxel_index).
  std::int64_t cell_id(std::int64_t voxel, int orientation) const {
    std::int64_t id = 0;
    if (__builtin_mul_overflow(voxel, std::int64_t(orientation_count), &id) ||
        __builtin_add_overflow(id, std::int64_t(orientation), &id))
      overflow("cell_id");
    return id;
  }

 private:
  [[noreturn]] void overflow(const char* what) const;
};

/// The grid for an object's bounds grown by `margin` (the gripper's reach). Throws
/// graspmap::Error for a non-positive resolution or a grid of absurd size (> max_cells cells, or
/// > kMaxGridCells whatever max_cells).
GridSpec make_grid(const Eigen::AlignedBox3d& bounds, double margin, double resolution, int orientation_count,
                   std::int64_t max_cells = kMaxGridCells);

}  // namespace graspmap
