#pragma once
// Maps for the tests: a sample map with cells spread over a small grid, and a valid map file
// edited in place with raw HDF5 calls (crafted and damaged files are made this way, in the tests).
#if __has_include(<hdf5.h>)
#include <hdf5.h>
#else
#include <hdf5/serial/hdf5.h>  // Debian keeps the serial headers here
#endif
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "graspmap/map.hpp"
#include "graspmap/map_io.hpp"
#include "graspmap/so3_grid.hpp"
#include "test_util.hpp"

namespace graspmap::test {

/// A map on a 4x3x2 grid of 72 orientations with `cells` cells spread over it.
inline GraspMap sample_map(int cells, int fingers = 3, unsigned seed = 7) {
  GraspMap m;
  m.grid = make_grid(Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.03, 0.02, 0.01)), 0.005,
                     0.01, 72);
  m.method = ScanMethod::Surface;
  m.version = "0.1.0-test";
  m.gripper_name = "test-jaw \u00e9";  // non-ASCII on purpose
  m.gripper_yaml = "name: test-jaw\nkind: parallel\n# comment with \"quotes\"\n";
  m.input_file = "/data/objects/mug.pcd";
  m.input_hash = "0123456789abcdef";
  m.input_from_object = Eigen::Matrix4d::Identity();
  m.input_from_object.block<3, 3>(0, 0) =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  m.input_from_object.block<3, 1>(0, 3) = Eigen::Vector3d(0.1, -0.2, 0.3);
  m.object_points = 12345;
  m.object_radius = 0.0712;
  m.finger_count = fingers;
  for (int k = 0; k < kMeasureCount; ++k) m.weights.weights[std::size_t(k)] = 0.1 * k + 1.0 / 3;
  m.timings = {{"load", 0.25}, {"evaluate", 12.5}, {"total", 13.0}};
  m.parameters = {{"friction", 0.5}, {"threads", 8}, {"compliance", 0.002}};
  const std::vector<Eigen::Quaterniond> rots = hopf_grid(72);
  std::mt19937_64 rng(seed);
  const std::int64_t total = m.grid.cell_count();
  std::int64_t id = 0;
  for (int i = 0; i < cells; ++i) {
    id += 1 + std::int64_t(rng() % std::uint64_t(std::max<std::int64_t>(1, total / (cells + 1))));
    if (id >= total) break;
    MapCell c;
    c.cell_id = id;
    c.position = m.grid.voxel_center(id / 72);
    c.rotation = rots[std::size_t(id % 72)];
    for (int k = 0; k < kMeasureCount; ++k)
      c.measures[std::size_t(k)] = double(rng() % 1000000) / 1000001.0 + 1e-17 * k;
    c.measures[kGrade] = double(rng() % 1000) / 999.0;
    for (int f = 0; f < fingers; ++f) {
      c.finger_support.push_back(int(rng() % 50));
      c.finger_travel.push_back(float(rng() % 1000) * 1.1e-5f);
    }
    m.cells.push_back(c);
  }
  m.counts = {total, total / 2, total / 3, std::int64_t(m.cells.size())};
  return m;
}

/// Writes a valid map, then edits it with raw HDF5 calls.
inline std::string edited_map(const TempDir& dir, const std::function<void(hid_t)>& edit,
                              const GraspMap& map = sample_map(6)) {
  const std::string path = dir.file("edited.h5");
  std::filesystem::remove(path);
  write_map(map, path);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  EXPECT_GE(file, 0);
  edit(file);
  H5Fclose(file);
  return path;
}

/// Replaces the grid's dims attribute (int32 [3]) of the map file.
inline void set_grid_dims(hid_t file, std::int32_t nx, std::int32_t ny, std::int32_t nz) {
  const hid_t g = H5Gopen2(file, "/grid", H5P_DEFAULT);
  const hid_t a = H5Aopen(g, "dims", H5P_DEFAULT);
  const std::int32_t dims[3] = {nx, ny, nz};
  EXPECT_GE(H5Awrite(a, H5T_NATIVE_INT32, dims), 0);
  H5Aclose(a);
  H5Gclose(g);
}

/// A map without cells whose grid dims, 2097152 x 2097152 x 4194304 voxels (2^64), overflow
/// every 64-bit voxel or cell count: written valid, then its dims edited.
inline std::string overflow_map(const TempDir& dir) {
  return edited_map(
      dir, [](hid_t f) { set_grid_dims(f, 2097152, 2097152, 4194304); }, sample_map(0));
}

}  // namespace graspmap::test
