// What read_map accepts (docs/map-format.md, "Guarantees and validation"): grid sizes in checked
// arithmetic, every value in its range, and declared dataset sizes bounded by the file's size.
// The bad files are valid maps edited in place (map_samples.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "analytic_shapes.hpp"
#include "graspmap/error.hpp"
#include "graspmap/grade_weights_io.hpp"
#include "graspmap/map_builder.hpp"
#include "map_samples.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

using test::edited_map;
using test::sample_map;
using test::TempDir;

using test::kInf;
using test::kNaN;

/// Reads `dataset` whole as T (`type`), lets `edit` change the values, writes them back.
template <class T>
std::function<void(hid_t)> edit_values(const char* dataset, hid_t type,
                                       std::function<void(std::vector<T>&)> edit) {
  return [=](hid_t f) {
    const hid_t ds = H5Dopen2(f, dataset, H5P_DEFAULT);
    ASSERT_GE(ds, 0) << dataset;
    const hid_t space = H5Dget_space(ds);
    std::vector<T> v(std::size_t(H5Sget_simple_extent_npoints(space)));
    EXPECT_GE(H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
    edit(v);
    EXPECT_GE(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
    H5Sclose(space);
    H5Dclose(ds);
  };
}

std::function<void(hid_t)> edit_doubles(const char* dataset, std::function<void(std::vector<double>&)> edit) {
  return edit_values<double>(dataset, H5T_NATIVE_DOUBLE, std::move(edit));
}

/// Sets element [row][col] of an n x cols float64 dataset.
std::function<void(hid_t)> set_double(const char* dataset, std::size_t cols, std::size_t row, std::size_t col,
                                      double value) {
  return edit_doubles(dataset, [=](std::vector<double>& v) { v[row * cols + col] = value; });
}

/// Replaces a numeric attribute of `object` with `values` (in the attribute's own type).
std::function<void(hid_t)> set_attribute(const char* object, const char* name, std::vector<double> values) {
  return [=](hid_t f) {
    const hid_t o = H5Oopen(f, object, H5P_DEFAULT);
    const hid_t a = H5Aopen(o, name, H5P_DEFAULT);
    ASSERT_GE(a, 0) << name;
    EXPECT_GE(H5Awrite(a, H5T_NATIVE_DOUBLE, values.data()), 0);
    H5Aclose(a);
    H5Oclose(o);
  };
}

/// Sets a string attribute of the root (replacing it when there is one).
std::function<void(hid_t)> set_root_string(const char* name, const char* value) {
  return [=](hid_t f) {
    if (H5Aexists(f, name) > 0) {
      EXPECT_GE(H5Adelete(f, name), 0);
    }
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, H5T_VARIABLE);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(f, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(H5Awrite(a, type, &value), 0);
    H5Aclose(a);
    H5Sclose(space);
    H5Tclose(type);
  };
}

/// The first cell's id in the sample map (the cell errors name).
std::string first_id() { return std::to_string(sample_map(6).cells[0].cell_id); }

// ------------------------------------------------------------------------------------------
// Grid arithmetic
// ------------------------------------------------------------------------------------------

TEST(GridArithmetic, ProductsPast64BitsThrowInsteadOfWrapping) {
  GridSpec g;
  g.dims = Eigen::Vector3i(2097152, 2097152, 4194304);  // 2^64 voxels: wrapped to 0 before
  EXPECT_FALSE(checked_cell_count(g.dims, 1));
  EXPECT_FALSE(checked_cell_count(Eigen::Vector3i(-1, 2, 3), 72));
  EXPECT_EQ(checked_cell_count(Eigen::Vector3i(4, 3, 2), 72), 1728);
  EXPECT_GRASPMAP_ERROR(g.voxel_count(), "GridSpec: voxel_count", "2097152 x 2097152 x 4194304");
  EXPECT_GRASPMAP_ERROR(g.cell_count(), "GridSpec: cell_count");
  EXPECT_GRASPMAP_ERROR(g.voxel_index({0, 0, 4194303}), "GridSpec: voxel_index");
  EXPECT_GRASPMAP_ERROR(g.cell_id(std::numeric_limits<std::int64_t>::max() / 2, 0), "GridSpec: cell_id");
  g.dims = Eigen::Vector3i(2048, 2048, 1024);  // 2^32 voxels x 72: fits, and counts exactly
  EXPECT_EQ(g.voxel_count(), std::int64_t(1) << 32);
  EXPECT_EQ(g.cell_count(), std::int64_t(72) << 32);
  EXPECT_EQ(g.voxel_index({2047, 2047, 1023}), (std::int64_t(1) << 32) - 1);
  g.dims = Eigen::Vector3i(0, 3, 2);
  EXPECT_GRASPMAP_ERROR(g.voxel_coords(5), "GridSpec: voxel_coords");
}

TEST(GridArithmetic, NoCallerRaisesTheCellLimit) {
  const Eigen::AlignedBox3d box(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(1.0));
  EXPECT_GRASPMAP_ERROR(make_grid(box, 0, 1e-4, 72, std::numeric_limits<std::int64_t>::max()),
                        "exceeds the limit of 1.1e+12 cells");
  // A given grid (compute --reference) whose dims overflow: refused, not wrapped to 0 cells.
  const std::string limit =
      "grid of 2097152 x 2097152 x 4194304 voxels x 72 orientations exceeds the limit of " +
      std::to_string(kMaxGridCells) + " cells";
  MapParams params;
  GridSpec g;
  g.dims = Eigen::Vector3i(2097152, 2097152, 4194304);
  params.grid = g;
  params.max_cells = std::numeric_limits<std::int64_t>::max();
  const ObjectModel object(test::box_cloud({0.03, 0.04, 0.05}, 0.005));
  EXPECT_GRASPMAP_ERROR(map_grid(object, test::parallel_gripper(), params), limit.c_str());
}

TEST(MapValidation, GridPastTheCellLimitIsRefused) {
  TempDir dir;
  const std::string path = test::overflow_map(dir);
  EXPECT_EQ(test::error_message([&] { read_map(path); }),
            path +
                ": attribute 'dims' on '/grid': 2097152 x 2097152 x 4194304 voxels x 72 orientations = "
                "1.33e+21 cells, more than the limit of 2^40 (1.1e+12) cells");
  // Just past the limit (2^40 / 72 voxels, rounded up), without any overflow.
  const std::string over = edited_map(
      dir, [](hid_t f) { test::set_grid_dims(f, 1 << 20, 1 << 20, 15); }, sample_map(0));
  EXPECT_GRASPMAP_ERROR(read_map(over), "attribute 'dims' on '/grid'", "more than the limit");
}

// ------------------------------------------------------------------------------------------
// Values
// ------------------------------------------------------------------------------------------

struct BadValue {
  std::function<void(hid_t)> edit;
  std::string message;  ///< after "<path>: "
};

TEST(MapValidation, EveryBadValueIsRefusedNamingItsDataset) {
  const std::size_t m = kMeasureCount;
  const std::string cell = "cell " + first_id();
  const std::vector<BadValue> cases = {
      {set_double("/cells/measures", m, 0, kGrade, kNaN),
       "dataset '/cells/measures': " + cell + ": 'grade' must be finite and in [0, 1], got nan"},
      {set_double("/cells/measures", m, 0, kGrade, kInf), "'grade' must be finite and in [0, 1], got inf"},
      {set_double("/cells/measures", m, 0, kGrade, 1.5), "'grade' must be finite and in [0, 1], got 1.5"},
      {set_double("/cells/measures", m, 0, kAlignmentMin, kNaN), "'alignment_min' must be finite"},
      {set_double("/cells/measures", m, 0, kCentroidDistance, -0.1),
       "'centroid_distance' must be finite and >= 0"},
      {set_double("/cells/measures", m, 0, kEpsilonL1, kInf),
       "'epsilon_l1' must be NaN (not computed) or finite and >= 0, got inf"},
      {set_double("/cells/measures", m, 0, kFrictionLoad, -kInf),
       "'friction_load' must be NaN (not computed) or inf"},
      {set_double("/cells/position", 3, 0, 1, kNaN), "dataset '/cells/position': " + cell + " is not finite"},
      {edit_doubles("/cells/quaternion",
                    [](std::vector<double>& v) { std::fill(v.begin(), v.begin() + 4, 0.0); }),
       "dataset '/cells/quaternion': " + cell + " is not a unit quaternion (norm 0)"},
      {set_double("/cells/quaternion", 4, 0, 0, 2.0),
       "dataset '/cells/quaternion': " + cell + " is not a unit"},
      {set_double("/cells/quaternion", 4, 0, 3, kNaN),
       "dataset '/cells/quaternion': " + cell + " is not finite"},
      {edit_values<std::int32_t>("/cells/finger_support", H5T_NATIVE_INT32, [](auto& v) { v[1] = -3; }),
       "dataset '/cells/finger_support': " + cell + " has a negative count (-3)"},
      {edit_values<float>("/cells/finger_travel", H5T_NATIVE_FLOAT, [](auto& v) { v[2] = float(kInf); }),
       "dataset '/cells/finger_travel': " + cell + " is not finite"},
      {edit_values<std::int64_t>("/cells/orientation", H5T_NATIVE_INT64, [](auto& v) { v[0] = 72; }),
       "dataset '/cells/orientation' has an orientation outside 0..71"},
      {edit_values<std::int64_t>("/cells/voxel", H5T_NATIVE_INT64, [](auto& v) { v[0] = -1; }),
       "dataset '/cells/voxel' has a voxel outside the grid"},
      {edit_values<std::int64_t>("/cells/cell_id", H5T_NATIVE_INT64, [](auto& v) { v[1] = v[0]; }),
       "dataset '/cells/cell_id' is not strictly ascending"},
      {edit_values<std::int64_t>("/cells/cell_id", H5T_NATIVE_INT64, [](auto& v) { std::swap(v[0], v[1]); }),
       "dataset '/cells/cell_id' is not strictly ascending"},
      {set_root_string("method", "sideways"),
       "attribute 'method' on '/' is 'sideways', expected 'surface' or 'volume'"},
      {set_root_string("observation", "partial"), "attribute 'observation' on '/' is 'partial', expected"},
      {set_attribute("/", "object_radius", {kNaN}),
       "attribute 'object_radius' on '/' must be finite and >= 0"},
      {set_attribute("/grid", "origin", {0, kInf, 0}), "attribute 'origin' on '/grid' is not finite"},
      {set_attribute("/grid", "resolution", {0}), "attribute 'resolution' on '/grid' must be > 0, got 0"},
      {set_attribute("/grid", "dims", {4, 0, 2}),
       "attribute 'dims' on '/grid' must be >= 1 each, got 4 x 0 x 2"},
      {set_attribute("/grid", "orientation_count", {100}),
       "attribute 'orientation_count' on '/grid' must be one of 72 (+ axes: 88), 576"},
      {set_double("/grid/orientations", 4, 5, 0, 0.3),
       "dataset '/grid/orientations': row 5 is not a unit quaternion"},
      {set_double("/metadata/input_from_object", 4, 1, 3, kNaN),
       "dataset '/metadata/input_from_object' is not a rigid transform"},
      {set_double("/metadata/input_from_object", 4, 0, 0, 2.0),
       "dataset '/metadata/input_from_object' is not a rigid transform"},
      {set_double("/metadata/weights", 1, kSupport, 0, -1),
       "dataset '/metadata/weights': 'support' must be finite and >= 0, got -1"},
      {edit_doubles("/metadata/weights",
                    [](std::vector<double>& v) { std::fill(v.begin(), v.end(), 1e308); }),
       "dataset '/metadata/weights': the weights sum to inf"},
      {set_attribute("/metadata/counts", "cells_graspable", {-5}),
       "attribute 'cells_graspable' on '/metadata/counts' must be >= 0, got -5"},
      {set_attribute("/metadata/timings", "total", {-1}),
       "attribute 'total' on '/metadata/timings' must be finite and >= 0, got -1"},
  };
  TempDir dir;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string path = edited_map(dir, cases[i].edit);
    const std::string prefix = path + ": ";
    EXPECT_GRASPMAP_ERROR(read_map(path), prefix.c_str(), cases[i].message.c_str());
  }
}

TEST(MapValidation, DocumentedNotComputedValuesStillRead) {
  // NaN for measures not computed (wrench measures without --wrench) or absent from older maps
  // (push, friction_load), inf for a weight that cannot be held.
  TempDir dir;
  const std::size_t m = kMeasureCount;
  const std::string path = edited_map(dir, [&](hid_t f) {
    set_double("/cells/measures", m, 0, kEpsilonL1, kNaN)(f);
    set_double("/cells/measures", m, 0, kForceClosure, kNaN)(f);
    set_double("/cells/measures", m, 1, kPush, kNaN)(f);
    set_double("/cells/measures", m, 2, kFrictionLoad, kInf)(f);
    set_double("/cells/quaternion", 4, 3, 0, sample_map(6).cells[3].rotation.w() * (1 + 1e-9))(f);
  });
  const GraspMap map = read_map(path);
  EXPECT_TRUE(std::isnan(map.cells[0].measures[kEpsilonL1]));
  EXPECT_TRUE(std::isnan(map.cells[1].measures[kPush]));
  EXPECT_EQ(map.cells[2].measures[kFrictionLoad], kInf);
}

TEST(MapValidation, WriteMapRefusesWhatReadMapWould) {
  TempDir dir;
  GraspMap map = sample_map(6);
  map.cells[2].measures[kGrade] = kNaN;
  EXPECT_GRASPMAP_ERROR(write_map(map, dir.file("m.h5")),
                        "m.h5: cannot write: dataset '/cells/measures': cell ",
                        "'grade' must be finite and in [0, 1], got nan");
  map = sample_map(6);
  map.cells[0].rotation = Eigen::Quaterniond(0, 0, 0, 0);
  EXPECT_GRASPMAP_ERROR(write_map(map, dir.file("m.h5")), "cannot write: dataset '/cells/quaternion'",
                        "not a unit quaternion (norm 0)");
  map = sample_map(6);
  map.grid.dims = Eigen::Vector3i(2097152, 2097152, 4194304);
  EXPECT_GRASPMAP_ERROR(write_map(map, dir.file("m.h5")), "cannot write: attribute 'dims' on '/grid'");
  EXPECT_TRUE(TempDir::entries_of(dir.path()).empty());
}

// ------------------------------------------------------------------------------------------
// Declared sizes against the file's size
// ------------------------------------------------------------------------------------------

/// Replaces `dataset` by an int64 dataset of `rows` rows with creation properties `plist`,
/// `fill(ds)` writing what it holds (nothing: no storage at all).
void replace_int64(hid_t f, const char* dataset, hsize_t rows, hid_t plist,
                   const std::function<void(hid_t)>& fill = {}) {
  EXPECT_GE(H5Ldelete(f, dataset, H5P_DEFAULT), 0);
  const hid_t space = H5Screate_simple(1, &rows, nullptr);
  const hid_t ds = H5Dcreate2(f, dataset, H5T_STD_I64LE, space, H5P_DEFAULT, plist, H5P_DEFAULT);
  EXPECT_GE(ds, 0);
  if (fill) fill(ds);
  H5Dclose(ds);
  H5Sclose(space);
}

hid_t chunked(hsize_t chunk_rows, bool deflate) {
  const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
  EXPECT_GE(H5Pset_chunk(plist, 1, &chunk_rows), 0);
  if (deflate) {
    EXPECT_GE(H5Pset_shuffle(plist), 0);
    EXPECT_GE(H5Pset_deflate(plist, 9), 0);
  }
  return plist;
}

TEST(MapValidation, DeclaredRowsPastTheFileAreRefusedBeforeAllocating) {
  TempDir dir;
  for (const hsize_t rows : {hsize_t(1) << 26, hsize_t(1) << 33}) {
    // Chunked, no chunk written: every row would read as the fill value, from no storage at all.
    const std::string path = edited_map(dir, [&](hid_t f) {
      const hid_t plist = chunked(1 << 16, false);
      replace_int64(f, "/cells/cell_id", rows, plist);
      H5Pclose(plist);
    });
    EXPECT_LT(std::filesystem::file_size(path), 200000u);
    const std::string declares =
        path + ": dataset '/cells/cell_id' declares " + std::to_string(rows) + " values";
    EXPECT_GRASPMAP_ERROR(read_map(path), declares.c_str(),
                          "from 0 bytes stored in the file: more than any compression gives (1032:1)");
  }
  // Contiguous, never written (HDF5 allocates it late): the same.
  const std::string path = edited_map(dir, [&](hid_t f) {
    const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_layout(plist, H5D_CONTIGUOUS);
    H5Pset_alloc_time(plist, H5D_ALLOC_TIME_LATE);
    replace_int64(f, "/cells/cell_id", hsize_t(1) << 26, plist);
    H5Pclose(plist);
  });
  EXPECT_GRASPMAP_ERROR(read_map(path),
                        "dataset '/cells/cell_id' declares 67108864 values (512 MiB) from 0 bytes");
}

TEST(MapValidation, DataAtDeflatesLimitStillReads) {
  // 8 MiB of zeros, shuffled and deflated as hard as zlib can (about 1000:1): within the bound,
  // so what refuses the file is its content (ids not ascending), not its size.
  TempDir dir;
  const std::string path = edited_map(dir, [&](hid_t f) {
    const hid_t plist = chunked(1 << 15, true);
    replace_int64(f, "/cells/cell_id", 1 << 20, plist, [](hid_t ds) {
      const std::vector<std::int64_t> zeros(1 << 20, 0);
      EXPECT_GE(H5Dwrite(ds, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros.data()), 0);
      EXPECT_GT(H5Dget_storage_size(ds) * 1032, hsize_t(8) << 20);
      EXPECT_LT(H5Dget_storage_size(ds) * 500, hsize_t(8) << 20)
          << "zlib no longer compresses zeros this well";
    });
    H5Pclose(plist);
  });
  EXPECT_GRASPMAP_ERROR(read_map(path),
                        "dataset '/cells/cell_id' is not strictly ascending (row 1: 0 after 0)");
}

TEST(MapValidation, BuildMapRefusesWeightsThatAreNotFinite) {
  const ObjectModel object(test::box_cloud({0.03, 0.04, 0.05}, 0.005));
  MapParams params;
  params.weights.weights[kSupport] = kNaN;
  EXPECT_GRASPMAP_ERROR(build_map(object, test::parallel_gripper(), params),
                        "MapParams::weights: 'support' must be finite and >= 0, got nan");
  params.weights.weights[kSupport] = params.weights.weights[kPolygonArea] = 1e308;
  EXPECT_GRASPMAP_ERROR(build_map(object, test::parallel_gripper(), params),
                        "MapParams::weights: the weights sum to inf");
}

}  // namespace
}  // namespace graspmap
