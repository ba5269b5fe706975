#pragma once
// The map's grid: voxels over the object's bounding box grown by the gripper's reach, times the
// orientations of an SO(3) grid. A cell = (voxel, orientation); its canonical pose is the voxel
// centre with that orientation.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace graspmap {

struct GridSpec {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< centre of voxel (0,0,0), object frame
  double resolution = 0.005;                         ///< voxel side (m)
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();    ///< voxels along x, y, z
  int orientation_count = 72;

  std::int64_t voxel_count() const { return std::int64_t(dims.x()) * dims.y() * dims.z(); }
  std::int64_t cell_count() const { return voxel_count() * orientation_count; }
  /// Linear voxel index: x fastest.
  std::int64_t voxel_index(const Eigen::Vector3i& v) const {
    return (std::int64_t(v.z()) * dims.y() + v.y()) * dims.x() + v.x();
  }
  Eigen::Vector3i voxel_coords(std::int64_t index) const;
  Eigen::Vector3d voxel_center(std::int64_t index) const;
  /// Cell id = voxel_index * orientation_count + orientation.
  std::int64_t cell_id(std::int64_t voxel, int orientation) const {
    return voxel * orientation_count + orientation;
  }
};

/// The grid for an object's bounds grown by `margin` (the gripper's reach). Throws
/// graspmap::Error for a non-positive resolution or a grid of absurd size (> max_cells cells).
GridSpec make_grid(const Eigen::AlignedBox3d& bounds, double margin, double resolution, int orientation_count,
                   std::int64_t max_cells = std::int64_t(1) << 40);

}  // namespace graspmap
