// Reading graspability maps from HDF5 (layout: docs/map-format.md; keep the two in step).
#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "graspmap/error.hpp"
#include "graspmap/map.hpp"
#include "graspmap/map_io.hpp"
#include "graspmap/so3_grid.hpp"
#include "io/file_type.hpp"
#include "io/map_checks.hpp"
#include "io/map_hdf5.hpp"
#include "io/map_reader.hpp"

namespace graspmap {
namespace {

using map_hdf5::Handle;
using map_hdf5::kFormat;
using map_hdf5::kFormatVersion;
using map_hdf5::Malformed;
using map_hdf5::Reader;

GraspMap read_contents(const std::string& path, hid_t file, std::uint64_t file_size) {
  const Reader r(path, file, file_size);
  GraspMap map;

  const Handle root = r.group("/");
  const std::string format = r.get_string(root, "/", "format");
  if (format != kFormat) r.fail("not a graspmap map (format '" + format + "', expected '" + kFormat + "')");
  const int version = r.get_number<std::int32_t>(root, "/", "format_version", H5T_NATIVE_INT32);
  if (version != kFormatVersion)
    r.fail("unsupported format_version " + std::to_string(version) + " (this build reads " +
           std::to_string(kFormatVersion) + ")");
  map.version = r.get_string(root, "/", "version");
  const std::string method = r.get_string(root, "/", "method");
  if (const auto m = parse_scan_method(method))
    map.method = *m;
  else
    r.fail("attribute 'method' on '/' is '" + method + "', expected 'surface' or 'volume'");
  map.gripper_name = r.get_string(root, "/", "gripper_name");
  map.input_file = r.get_string(root, "/", "input_file");
  map.input_hash = r.get_string(root, "/", "input_hash");
  map.finger_count = r.get_number<std::int32_t>(root, "/", "finger_count", H5T_NATIVE_INT32);
  if (map.finger_count < 0) r.fail("attribute 'finger_count' on '/' must be >= 0");
  const std::int64_t points = r.get_number<std::int64_t>(root, "/", "object_points", H5T_NATIVE_INT64);
  if (points < 0) r.fail("attribute 'object_points' on '/' must be >= 0");
  map.object_points = std::size_t(points);
  map.object_radius = r.get_number<double>(root, "/", "object_radius", H5T_NATIVE_DOUBLE);
  const std::string order = r.get_string(root, "/", "quaternion_order");
  if (order != "wxyz") r.fail("attribute 'quaternion_order' on '/' is '" + order + "', expected 'wxyz'");
  // Observation (docs/observation.md); maps written before it have neither attribute.
  if (Reader::has_attribute(root, "observation")) {
    const std::string observation = r.get_string(root, "/", "observation");
    if (const auto o = parse_observation(observation))
      map.observation = *o;
    else
      r.fail("attribute 'observation' on '/' is '" + observation +
             "', expected 'single_view', 'complete' or 'not_computed'");
  }
  if (Reader::has_attribute(root, "viewpoint")) {
    const auto vp = r.get_numbers<double>(root, "/", "viewpoint", H5T_NATIVE_DOUBLE, 3);
    map.viewpoint = Eigen::Vector3d(vp[0], vp[1], vp[2]);
    if (!map.viewpoint->allFinite()) r.fail("attribute 'viewpoint' on '/' is not finite");
  }
  // The support plane (docs/map-format.md); maps without a support, and older ones, lack it.
  if (Reader::has_attribute(root, "support_plane")) {
    const auto s = r.get_numbers<double>(root, "/", "support_plane", H5T_NATIVE_DOUBLE, 4);
    map.support = SupportPlane{Eigen::Vector3d(s[0], s[1], s[2]), s[3]};
    if (!map.support->valid())
      r.fail("attribute 'support_plane' on '/' must be a finite unit normal and a finite offset");
  }

  // Grid.
  const Handle grid = r.group("/grid");
  const auto origin = r.get_numbers<double>(grid, "/grid", "origin", H5T_NATIVE_DOUBLE, 3);
  const auto dims = r.get_numbers<std::int64_t>(grid, "/grid", "dims", H5T_NATIVE_INT64, 3);
  GridSpec& g = map.grid;
  g.origin = Eigen::Vector3d(origin[0], origin[1], origin[2]);
  g.resolution = r.get_number<double>(grid, "/grid", "resolution", H5T_NATIVE_DOUBLE);
  g.orientation_count = r.get_number<std::int32_t>(grid, "/grid", "orientation_count", H5T_NATIVE_INT32);
  for (int a = 0; a < 3; ++a) {
    if (dims[std::size_t(a)] < 0 || dims[std::size_t(a)] > std::numeric_limits<int>::max())
      r.fail("attribute 'dims' on '/grid' is out of range");
    g.dims[a] = int(dims[std::size_t(a)]);
  }
  if (const std::string problem = map_checks::grid_problem(g); !problem.empty()) r.fail(problem);
  const auto rows = r.get_array<double>("/grid/orientations", H5T_NATIVE_DOUBLE, 2, g.orientation_count, 4);
  for (int o = 0; o < g.orientation_count; ++o) {
    const double* q = rows.data() + 4 * std::size_t(o);
    if (const std::string problem =
            map_checks::orientation_problem(Eigen::Quaterniond(q[0], q[1], q[2], q[3]), o);
        !problem.empty())
      r.fail(problem);
  }

  // Cells.
  r.group("/cells");
  const std::vector<std::int64_t> ids =
      r.get_array<std::int64_t>("/cells/cell_id", H5T_NATIVE_INT64, 1, -1, -1);
  const hssize_t n = hssize_t(ids.size());
  for (std::size_t i = 1; i < ids.size(); ++i)
    if (ids[i] <= ids[i - 1])
      r.fail("dataset '/cells/cell_id' is not strictly ascending (row " + std::to_string(i) + ": " +
             std::to_string(ids[i]) + " after " + std::to_string(ids[i - 1]) + ")");
  const auto voxel = r.get_array<std::int64_t>("/cells/voxel", H5T_NATIVE_INT64, 1, n, -1);
  const auto orientation = r.get_array<std::int64_t>("/cells/orientation", H5T_NATIVE_INT64, 1, n, -1);
  const auto pos = r.get_array<double>("/cells/position", H5T_NATIVE_DOUBLE, 2, n, 3);
  const auto quat = r.get_array<double>("/cells/quaternion", H5T_NATIVE_DOUBLE, 2, n, 4);
  hsize_t mdims[2];
  const auto meas = r.get_array<double>("/cells/measures", H5T_NATIVE_DOUBLE, 2, n, -1, mdims);
  const auto f = hssize_t(map.finger_count);
  const auto support = r.get_array<std::int32_t>("/cells/finger_support", H5T_NATIVE_INT32, 2, n, f);
  const auto travel = r.get_array<float>("/cells/finger_travel", H5T_NATIVE_FLOAT, 2, n, f);
  // Optional: maps written before the observation flags read as all observed (0).
  std::vector<std::uint8_t> unobserved;
  if (r.exists("/cells/unobserved")) {
    unobserved = r.get_array<std::uint8_t>("/cells/unobserved", H5T_NATIVE_UINT8, 1, n, -1);
  }

  // Measures by name, so that a file with extra (newer) columns still reads.
  const std::vector<std::string> names =
      r.get_strings(r.dataset("/cells/measures"), "/cells/measures", "names");
  if (names.size() != mdims[1])
    r.fail("attribute 'names' on '/cells/measures' has " + std::to_string(names.size()) + " names for " +
           std::to_string(mdims[1]) + " columns");
  // Measures added since the format's first version (push, friction_load) read as NaN from older
  // maps.
  constexpr std::size_t kAbsent = std::numeric_limits<std::size_t>::max();
  const auto added_later = [](int k) { return k == kPush || k == kFrictionLoad; };
  std::array<std::size_t, kMeasureCount> column{};
  for (int k = 0; k < kMeasureCount; ++k) {
    const std::string_view want = measure_names()[std::size_t(k)];
    const auto it = std::find(names.begin(), names.end(), want);
    if (it == names.end() && !added_later(k))
      r.fail("dataset '/cells/measures' lacks measure '" + std::string(want) + "'");
    column[std::size_t(k)] = it == names.end() ? kAbsent : std::size_t(it - names.begin());
  }

  const std::int64_t oc = g.orientation_count, voxels = g.voxel_count();
  map.cells.resize(std::size_t(n));
  const std::size_t mc = mdims[1];
  for (std::size_t i = 0; i < std::size_t(n); ++i) {
    MapCell& c = map.cells[i];
    c.cell_id = ids[i];
    if (voxel[i] < 0 || voxel[i] >= voxels) r.fail("dataset '/cells/voxel' has a voxel outside the grid");
    if (orientation[i] < 0 || orientation[i] >= oc)
      r.fail("dataset '/cells/orientation' has an orientation outside 0.." + std::to_string(oc - 1));
    if (ids[i] != voxel[i] * oc + orientation[i])
      r.fail("cell " + std::to_string(ids[i]) + ": cell_id != voxel * orientation_count + orientation");
    c.position = Eigen::Vector3d(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
    c.rotation = Eigen::Quaterniond(quat[4 * i], quat[4 * i + 1], quat[4 * i + 2], quat[4 * i + 3]);
    for (int k = 0; k < kMeasureCount; ++k)
      c.measures[std::size_t(k)] = column[std::size_t(k)] == kAbsent
                                       ? std::numeric_limits<double>::quiet_NaN()
                                       : meas[i * mc + column[std::size_t(k)]];
    c.finger_support.assign(support.begin() + std::ptrdiff_t(i * std::size_t(f)),
                            support.begin() + std::ptrdiff_t((i + 1) * std::size_t(f)));
    c.finger_travel.assign(travel.begin() + std::ptrdiff_t(i * std::size_t(f)),
                           travel.begin() + std::ptrdiff_t((i + 1) * std::size_t(f)));
    c.unobserved = unobserved.empty() ? 0 : unobserved[i];
    if (const std::string problem = map_checks::cell_problem(c, map.finger_count); !problem.empty())
      r.fail(problem);
  }

  // Metadata.
  r.group("/metadata");
  map.gripper_yaml = r.get_string_dataset("/metadata/gripper_yaml");
  {
    const auto m4 = r.get_array<double>("/metadata/input_from_object", H5T_NATIVE_DOUBLE, 2, 4, 4);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        map.input_from_object(i, j) = m4[std::size_t(4) * std::size_t(i) + std::size_t(j)];
  }
  {
    hsize_t wd[2];
    const auto w = r.get_array<double>("/metadata/weights", H5T_NATIVE_DOUBLE, 1, -1, -1, wd);
    const auto wnames = r.get_strings(r.dataset("/metadata/weights"), "/metadata/weights", "names");
    if (wnames.size() != w.size())
      r.fail("attribute 'names' on '/metadata/weights' has " + std::to_string(wnames.size()) + " names for " +
             std::to_string(w.size()) + " weights");
    for (int k = 0; k < kMeasureCount; ++k) {
      const std::string_view want = measure_names()[std::size_t(k)];
      const auto it = std::find(wnames.begin(), wnames.end(), want);
      if (it == wnames.end() && column[std::size_t(k)] == kAbsent) continue;  // weight 0
      if (it == wnames.end()) r.fail("dataset '/metadata/weights' lacks measure '" + std::string(want) + "'");
      map.weights.weights[std::size_t(k)] = w[std::size_t(it - wnames.begin())];
    }
  }
  {
    const Handle counts = r.group("/metadata/counts");
    const std::string where = "/metadata/counts";
    map.counts.cells_in_grid = r.get_number<std::int64_t>(counts, where, "cells_in_grid", H5T_NATIVE_INT64);
    map.counts.cells_evaluated =
        r.get_number<std::int64_t>(counts, where, "cells_evaluated", H5T_NATIVE_INT64);
    map.counts.cells_collision_free =
        r.get_number<std::int64_t>(counts, where, "cells_collision_free", H5T_NATIVE_INT64);
    map.counts.cells_graspable =
        r.get_number<std::int64_t>(counts, where, "cells_graspable", H5T_NATIVE_INT64);
    map.timings = r.get_all_numbers(r.group("/metadata/timings"), "/metadata/timings");
    map.parameters = r.get_all_numbers(r.group("/metadata/parameters"), "/metadata/parameters");
  }
  if (const std::string problem = map_checks::metadata_problem(map); !problem.empty()) r.fail(problem);
  return map;
}

}  // namespace

GraspMap read_map(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw Error(path + ": cannot open: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))  // a FIFO would block HDF5, a device feed it without end
    throw Error(path + ": cannot open: it is " + io::file_type_name(st.st_mode) + ", not a regular file");
  const map_hdf5::Lock hdf5;
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 <= 0) throw Error(path + ": not an HDF5 file (or truncated)");
  const Handle file = Handle::checked(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                                      [&] { throw Error(path + ": not an HDF5 file (or truncated)"); });
  try {
    return read_contents(path, file.get(), std::uint64_t(st.st_size));
  } catch (const Malformed& e) {
    throw Error(path + ": malformed map: " + e.detail + " (the file may be truncated)");
  } catch (const std::bad_alloc&) {  // what the declared sizes allowed (map_reader.cpp) did not fit
    throw Error(path + ": not enough memory to read the map");
  }
}

}  // namespace graspmap
