// libFuzzer target: read_map's checks of the values in a map file. The fuzzer's bytes do not go
// to the HDF5 library's own parser (third-party code): they are decoded into edits of a
// well-formed map (one value written into one element of a dataset or an attribute), and read_map
// must then either return a map that keeps its promises or throw one line naming the file.
// An edit is 11 bytes: target (1), element (2, little-endian), value (8: a double or an int64).
#if __has_include(<hdf5.h>)
#include <hdf5.h>
#else
#include <hdf5/serial/hdf5.h>
#endif
#include <unistd.h>

#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "../map_cells.hpp"
#include "fuzz_check.hpp"
#include "graspmap/map.hpp"
#include "graspmap/map_io.hpp"
#include "graspmap/so3_grid.hpp"

namespace {

using namespace graspmap;

struct Target {
  const char* object;     // dataset, or the object holding the attribute
  const char* attribute;  // nullptr: the dataset itself
  bool integer;           // written as int64 (HDF5 converts to the stored type), else as double
};

constexpr std::array<Target, 22> kTargets = {{
    {"/cells/cell_id", nullptr, true},
    {"/cells/voxel", nullptr, true},
    {"/cells/orientation", nullptr, true},
    {"/cells/position", nullptr, false},
    {"/cells/quaternion", nullptr, false},
    {"/cells/measures", nullptr, false},
    {"/cells/finger_support", nullptr, true},
    {"/cells/finger_travel", nullptr, false},
    {"/cells/unobserved", nullptr, true},
    {"/grid/orientations", nullptr, false},
    {"/metadata/input_from_object", nullptr, false},
    {"/metadata/weights", nullptr, false},
    {"/grid", "resolution", false},
    {"/grid", "origin", false},
    {"/grid", "dims", true},
    {"/grid", "orientation_count", true},
    {"/metadata/counts", "cells_graspable", true},
    {"/metadata/counts", "cells_in_grid", true},
    {"/", "object_radius", false},
    {"/", "finger_count", true},
    {"/", "support_plane", false},
    {"/", "object_points", true},
}};

GraspMap base_map() {
  GraspMap m;
  m.grid = make_grid(Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.03, 0.02, 0.01)), 0.005,
                     0.01, 72);
  m.method = ScanMethod::Surface;
  m.version = "fuzz";
  m.gripper_name = "fuzz-jaw";
  m.gripper_yaml = "name: fuzz-jaw\n";
  m.input_from_object = Eigen::Matrix4d::Identity();
  m.object_points = 100;
  m.object_radius = 0.05;
  m.finger_count = 2;
  m.weights = GradeWeights::defaults();
  m.support = SupportPlane{Eigen::Vector3d::UnitZ(), 0.01};
  const std::vector<Eigen::Quaterniond> rots = hopf_grid(72);
  for (std::int64_t id = 5; id < m.grid.cell_count() && m.cells.size() < 12; id += 977)
    m.cells.push_back(test::plausible_cell(m.grid, rots, id));
  m.counts = {m.grid.cell_count(), 1000, 100, std::int64_t(m.cells.size())};
  return m;
}

std::string temp_folder() {
  return std::filesystem::is_directory("/dev/shm") ? "/dev/shm"
                                                   : std::filesystem::temp_directory_path().string();
}

// Writes `value` into element `element` (modulo its size) of the target.
void apply(hid_t file, const Target& t, std::uint16_t element, const std::uint8_t* value) {
  const hid_t mem = t.integer ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE;
  double d;
  std::int64_t i;
  std::memcpy(&d, value, 8);
  std::memcpy(&i, value, 8);
  const void* v = t.integer ? static_cast<const void*>(&i) : static_cast<const void*>(&d);
  if (!t.attribute) {
    const hid_t ds = H5Dopen2(file, t.object, H5P_DEFAULT);
    if (ds < 0) return;
    const hid_t space = H5Dget_space(ds);
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    const int rank = H5Sget_simple_extent_ndims(space);
    if (n > 0 && rank >= 0 && rank <= 2) {
      hsize_t dims[2] = {1, 1};
      H5Sget_simple_extent_dims(space, dims, nullptr);
      const hsize_t flat = hsize_t(element) % hsize_t(n);
      hsize_t at[2] = {rank == 2 ? flat / dims[1] : flat, rank == 2 ? flat % dims[1] : 0};
      hsize_t one[2] = {1, 1};
      if (rank == 0 || H5Sselect_hyperslab(space, H5S_SELECT_SET, at, nullptr, one, nullptr) >= 0) {
        const hid_t mspace = H5Screate_simple(1, one, nullptr);
        H5Dwrite(ds, mem, mspace, space, H5P_DEFAULT, v);
        H5Sclose(mspace);
      }
    }
    H5Sclose(space);
    H5Dclose(ds);
    return;
  }
  const hid_t a = H5Aopen_by_name(file, t.object, t.attribute, H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) return;
  const hid_t space = H5Aget_space(a);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n > 0 && n <= 16) {
    std::vector<std::int64_t> ints(static_cast<std::size_t>(n));
    std::vector<double> doubles(static_cast<std::size_t>(n));
    if (t.integer ? H5Aread(a, mem, ints.data()) >= 0 : H5Aread(a, mem, doubles.data()) >= 0) {
      const std::size_t k = element % std::size_t(n);
      t.integer ? void(ints[k] = i) : void(doubles[k] = d);
      t.integer ? H5Awrite(a, mem, ints.data()) : H5Awrite(a, mem, doubles.data());
    }
  }
  H5Sclose(space);
  H5Aclose(a);
}

// What a map read_map returns promises (docs/map-format.md).
void check_map(const GraspMap& m) {
  FUZZ_CHECK(m.grid.resolution > 0 && std::isfinite(m.grid.resolution));
  FUZZ_CHECK(m.grid.origin.allFinite());
  FUZZ_CHECK((m.grid.dims.array() >= 1).all());
  const std::int64_t total = m.grid.cell_count();  // checked arithmetic: throws past the limit
  std::int64_t previous = -1;
  for (const MapCell& c : m.cells) {
    FUZZ_CHECK(c.cell_id > previous && c.cell_id < total);
    previous = c.cell_id;
    FUZZ_CHECK(c.position.allFinite());
    FUZZ_CHECK(std::abs(c.rotation.norm() - 1.0) < 1e-5);
    const double g = c.measures[kGrade];
    FUZZ_CHECK(g >= 0 && g <= 1);
    for (int s : c.finger_support) FUZZ_CHECK(s >= 0);
  }
  FUZZ_CHECK(m.counts.cells_graspable >= 0 && m.counts.cells_in_grid >= 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string folder = temp_folder();
  static const std::string base = folder + "/graspmap-fuzz-base-" + std::to_string(::getpid()) + ".h5";
  // HDF5 keeps freed blocks on its free lists only up to 1 MB per list by default; the metadata
  // cache of every H5Fopen is larger, so each execution got fresh pages for it (under ASan, a new
  // mapping): unlimited lists recycle it, about 4 times as many executions per second (140 to 550 under
  // ASan).
  static const bool limits = (H5set_free_list_limits(-1, -1, -1, -1, -1, -1), true);
  static const bool written = (write_map(base_map(), base), true);
  (void)limits;
  (void)written;
  const std::string path = folder + "/graspmap-fuzz-" + std::to_string(::getpid()) + ".h5";
  // The base map's bytes, written afresh (std::filesystem::copy_file gives up on EINTR, which
  // libFuzzer's timer signal causes now and then; the stream retries).
  static const std::string image = [&] {
    std::ifstream in(base, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(image.data(), std::streamsize(image.size()));
    FUZZ_CHECK(out.good());
  }
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  FUZZ_CHECK(file >= 0);
  for (std::size_t at = 0; at + 11 <= size && at < 11 * 16; at += 11) {
    std::uint16_t element = 0;
    std::memcpy(&element, data + at + 1, 2);
    apply(file, kTargets[data[at] % kTargets.size()], element, data + at + 3);
  }
  H5Fclose(file);
  fuzz::expect_result_or_error(
      path, [&] { return read_map(path); }, check_map);
  return 0;
}
