// Reading graspability maps from HDF5 (layout: docs/map-format.md; keep the two in step).
#include <H5Cpp.h>
#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <numeric>
#include <string>
#include <vector>

#include "graspmap/error.hpp"
#include "graspmap/map.hpp"
#include "graspmap/so3_grid.hpp"
#include "graspmap/map_io.hpp"
#include "io/map_hdf5.hpp"

namespace graspmap {
namespace {

using map_hdf5::hdf5_mutex;
using map_hdf5::kFormat;
using map_hdf5::kFormatVersion;

std::string h5_reason(const H5::Exception& e) {
  std::string s = e.getDetailMsg();
  return s.empty() ? std::string("HDF5 error") : s;
}

// ---------------------------------------------------------------------------------------------
// Reading
// ---------------------------------------------------------------------------------------------

class Reader {
 public:
  Reader(const std::string& path, H5::H5File& file) : path_(path), file_(file) {}

  [[noreturn]] void fail(const std::string& what) const { throw Error(path_ + ": " + what); }

  bool exists(const std::string& object_path) const {
    // H5Lexists needs every intermediate link to exist: walk the path.
    if (object_path == "/") return true;
    std::string sofar;
    std::size_t pos = 1;
    while (pos <= object_path.size()) {
      const std::size_t next = std::min(object_path.find('/', pos), object_path.size());
      sofar = object_path.substr(0, next);
      if (H5Lexists(file_.getId(), sofar.c_str(), H5P_DEFAULT) <= 0) return false;
      pos = next + 1;
    }
    return true;
  }

  H5::Group group(const std::string& p) const {
    if (!exists(p)) fail("missing group '" + p + "'");
    try {
      return file_.openGroup(p);
    } catch (const H5::Exception&) {
      fail("'" + p + "' is not a group");
    }
  }

  H5::DataSet dataset(const std::string& p) const {
    if (!exists(p)) fail("missing dataset '" + p + "'");
    try {
      return file_.openDataSet(p);
    } catch (const H5::Exception&) {
      fail("'" + p + "' is not a dataset");
    }
  }

  H5::Attribute attribute(const H5::H5Object& obj, const std::string& where, const std::string& name) const {
    if (!obj.attrExists(name)) fail("missing attribute '" + name + "' on '" + where + "'");
    return obj.openAttribute(name);
  }

  static std::string label(const std::string& where, const std::string& name) {
    return "attribute '" + name + "' on '" + where + "'";
  }

  std::string get_string(const H5::H5Object& obj, const std::string& where, const std::string& name) const {
    H5::Attribute a = attribute(obj, where, name);
    if (a.getTypeClass() != H5T_STRING) fail(label(where, name) + " is not a string");
    if (a.getSpace().getSimpleExtentNpoints() != 1) fail(label(where, name) + " is not a single string");
    std::string s;
    a.read(a.getStrType(), s);
    return s;
  }

  /// Numeric attribute with `count` elements (1 for a scalar), converted to T.
  template <class T>
  std::vector<T> get_numbers(const H5::H5Object& obj, const std::string& where, const std::string& name,
                             const H5::PredType& mem_type, hssize_t count) const {
    H5::Attribute a = attribute(obj, where, name);
    const H5T_class_t cls = a.getTypeClass();
    if (cls != H5T_INTEGER && cls != H5T_FLOAT) fail(label(where, name) + " is not numeric");
    if (a.getSpace().getSimpleExtentNpoints() != count)
      fail(label(where, name) + " must have " + std::to_string(count) + " value(s), has " +
           std::to_string(a.getSpace().getSimpleExtentNpoints()));
    std::vector<T> v(static_cast<std::size_t>(count));
    a.read(mem_type, v.data());
    return v;
  }

  template <class T>
  T get_number(const H5::H5Object& obj, const std::string& where, const std::string& name,
               const H5::PredType& mem_type) const {
    return get_numbers<T>(obj, where, name, mem_type, 1)[0];
  }

  /// A string-array attribute (variable- or fixed-length strings).
  std::vector<std::string> get_strings(const H5::H5Object& obj, const std::string& where,
                                       const std::string& name) const {
    H5::Attribute a = attribute(obj, where, name);
    if (a.getTypeClass() != H5T_STRING) fail(label(where, name) + " is not a string array");
    const hssize_t n = a.getSpace().getSimpleExtentNpoints();
    std::vector<std::string> out;
    if (n <= 0) return out;
    const H5::StrType ft = a.getStrType();
    if (ft.isVariableStr()) {
      std::vector<char*> ptrs(std::size_t(n), nullptr);
      H5::StrType mt(H5::PredType::C_S1, H5T_VARIABLE);
      mt.setCset(ft.getCset());
      a.read(mt, ptrs.data());
      for (char* p : ptrs) out.emplace_back(p ? p : "");
      H5::DataSpace space = a.getSpace();
      H5Dvlen_reclaim(mt.getId(), space.getId(), H5P_DEFAULT, ptrs.data());
    } else {
      const std::size_t len = ft.getSize();
      std::vector<char> buf(std::size_t(n) * len);
      a.read(ft, buf.data());
      for (hssize_t i = 0; i < n; ++i) {
        const char* p = buf.data() + std::size_t(i) * len;
        out.emplace_back(p, strnlen(p, len));
      }
    }
    return out;
  }

  /// Reads a rank-`rank` numeric dataset; checks rows (when >= 0) and columns (when >= 0).
  template <class T>
  std::vector<T> get_array(const std::string& p, const H5::PredType& mem_type, int rank,
                           hssize_t rows, hssize_t cols, hsize_t* out_dims = nullptr) const {
    H5::DataSet ds = dataset(p);
    const H5T_class_t cls = ds.getTypeClass();
    if (cls != H5T_INTEGER && cls != H5T_FLOAT) fail("dataset '" + p + "' is not numeric");
    H5::DataSpace space = ds.getSpace();
    if (space.getSimpleExtentNdims() != rank)
      fail("dataset '" + p + "' must have " + std::to_string(rank) + " dimension(s), has " +
           std::to_string(space.getSimpleExtentNdims()));
    hsize_t dims[2] = {0, 0};
    space.getSimpleExtentDims(dims);
    if (rows >= 0 && dims[0] != hsize_t(rows))
      fail("dataset '" + p + "' has " + std::to_string(dims[0]) + " rows, expected " + std::to_string(rows));
    if (rank == 2 && cols >= 0 && dims[1] != hsize_t(cols))
      fail("dataset '" + p + "' has " + std::to_string(dims[1]) + " columns, expected " + std::to_string(cols));
    if (out_dims) {
      out_dims[0] = dims[0];
      out_dims[1] = rank == 2 ? dims[1] : 1;
    }
    const hsize_t total = dims[0] * (rank == 2 ? dims[1] : 1);
    std::vector<T> v(total);
    if (total > 0) ds.read(v.data(), mem_type);
    return v;
  }

  /// Every (numeric) attribute of a group, by name.
  std::map<std::string, double> get_all_numbers(const H5::Group& g, const std::string& where) const {
    std::map<std::string, double> out;
    const int n = g.getNumAttrs();
    for (int i = 0; i < n; ++i) {
      const hid_t id = H5Aopen_by_idx(g.getId(), ".", H5_INDEX_NAME, H5_ITER_INC, hsize_t(i),
                                      H5P_DEFAULT, H5P_DEFAULT);
      if (id < 0) fail("cannot read the attributes of '" + where + "'");
      const ssize_t len = H5Aget_name(id, 0, nullptr);
      std::string name(len > 0 ? std::size_t(len) : 0, '\0');
      if (len > 0) H5Aget_name(id, std::size_t(len) + 1, name.data());
      H5Aclose(id);
      out[name] = get_number<double>(g, where, name, H5::PredType::NATIVE_DOUBLE);
    }
    return out;
  }

 private:
  const std::string& path_;
  H5::H5File& file_;
};

GraspMap read_contents(const std::string& path, H5::H5File& file) {
  using P = H5::PredType;
  const Reader r(path, file);
  GraspMap map;

  const H5::Group root = r.group("/");
  const std::string format = r.get_string(root, "/", "format");
  if (format != kFormat) r.fail("not a graspmap map (format '" + format + "', expected '" + kFormat + "')");
  const int version = r.get_number<std::int32_t>(root, "/", "format_version", P::NATIVE_INT32);
  if (version != kFormatVersion)
    r.fail("unsupported format_version " + std::to_string(version) + " (this build reads " +
           std::to_string(kFormatVersion) + ")");
  map.version = r.get_string(root, "/", "version");
  const std::string method = r.get_string(root, "/", "method");
  if (const auto m = parse_scan_method(method)) map.method = *m;
  else r.fail("attribute 'method' on '/' is '" + method + "', expected 'surface' or 'volume'");
  map.gripper_name = r.get_string(root, "/", "gripper_name");
  map.input_file = r.get_string(root, "/", "input_file");
  map.input_hash = r.get_string(root, "/", "input_hash");
  map.finger_count = r.get_number<std::int32_t>(root, "/", "finger_count", P::NATIVE_INT32);
  if (map.finger_count < 0) r.fail("attribute 'finger_count' on '/' must be >= 0");
  const std::int64_t points = r.get_number<std::int64_t>(root, "/", "object_points", P::NATIVE_INT64);
  if (points < 0) r.fail("attribute 'object_points' on '/' must be >= 0");
  map.object_points = std::size_t(points);
  map.object_radius = r.get_number<double>(root, "/", "object_radius", P::NATIVE_DOUBLE);
  const std::string order = r.get_string(root, "/", "quaternion_order");
  if (order != "wxyz") r.fail("attribute 'quaternion_order' on '/' is '" + order + "', expected 'wxyz'");
  // Observation (docs/observation.md); maps written before it have neither attribute.
  if (root.attrExists("observation")) {
    const std::string observation = r.get_string(root, "/", "observation");
    if (const auto o = parse_observation(observation)) map.observation = *o;
    else r.fail("attribute 'observation' on '/' is '" + observation +
                "', expected 'single_view', 'complete' or 'not_computed'");
  }
  if (root.attrExists("viewpoint")) {
    const auto vp = r.get_numbers<double>(root, "/", "viewpoint", P::NATIVE_DOUBLE, 3);
    map.viewpoint = Eigen::Vector3d(vp[0], vp[1], vp[2]);
    if (!map.viewpoint->allFinite()) r.fail("attribute 'viewpoint' on '/' is not finite");
  }

  // Grid.
  const H5::Group grid = r.group("/grid");
  const auto origin = r.get_numbers<double>(grid, "/grid", "origin", P::NATIVE_DOUBLE, 3);
  const auto dims = r.get_numbers<std::int64_t>(grid, "/grid", "dims", P::NATIVE_INT64, 3);
  GridSpec& g = map.grid;
  g.origin = Eigen::Vector3d(origin[0], origin[1], origin[2]);
  g.resolution = r.get_number<double>(grid, "/grid", "resolution", P::NATIVE_DOUBLE);
  g.orientation_count = r.get_number<std::int32_t>(grid, "/grid", "orientation_count", P::NATIVE_INT32);
  for (int a = 0; a < 3; ++a) {
    if (dims[std::size_t(a)] < 0 || dims[std::size_t(a)] > std::numeric_limits<int>::max())
      r.fail("attribute 'dims' on '/grid' is out of range");
    g.dims[a] = int(dims[std::size_t(a)]);
  }
  if (!(g.resolution > 0) || !std::isfinite(g.resolution))
    r.fail("attribute 'resolution' on '/grid' must be > 0");
  if (g.orientation_count <= 0) r.fail("attribute 'orientation_count' on '/grid' must be > 0");
  r.get_array<double>("/grid/orientations", P::NATIVE_DOUBLE, 2, g.orientation_count, 4);

  // Cells.
  r.group("/cells");
  const std::vector<std::int64_t> ids = r.get_array<std::int64_t>("/cells/cell_id", P::NATIVE_INT64, 1, -1, -1);
  const hssize_t n = hssize_t(ids.size());
  const auto voxel = r.get_array<std::int64_t>("/cells/voxel", P::NATIVE_INT64, 1, n, -1);
  const auto orientation = r.get_array<std::int64_t>("/cells/orientation", P::NATIVE_INT64, 1, n, -1);
  const auto pos = r.get_array<double>("/cells/position", P::NATIVE_DOUBLE, 2, n, 3);
  const auto quat = r.get_array<double>("/cells/quaternion", P::NATIVE_DOUBLE, 2, n, 4);
  hsize_t mdims[2];
  const auto meas = r.get_array<double>("/cells/measures", P::NATIVE_DOUBLE, 2, n, -1, mdims);
  const auto f = hssize_t(map.finger_count);
  const auto support = r.get_array<std::int32_t>("/cells/finger_support", P::NATIVE_INT32, 2, n, f);
  const auto travel = r.get_array<float>("/cells/finger_travel", P::NATIVE_FLOAT, 2, n, f);
  // Optional: maps written before the observation flags read as all observed (0).
  std::vector<std::uint8_t> unobserved;
  if (r.exists("/cells/unobserved")) {
    unobserved = r.get_array<std::uint8_t>("/cells/unobserved", P::NATIVE_UINT8, 1, n, -1);
    const unsigned limit = map.finger_count >= 8 ? 256u : (1u << map.finger_count);
    for (std::uint8_t u : unobserved)
      if (u >= limit)
        r.fail("dataset '/cells/unobserved' has bits for fingers beyond finger_count = " +
               std::to_string(map.finger_count));
  }

  // Measures by name, so that a file with extra (newer) columns still reads.
  const std::vector<std::string> names = r.get_strings(r.dataset("/cells/measures"), "/cells/measures", "names");
  if (names.size() != mdims[1])
    r.fail("attribute 'names' on '/cells/measures' has " + std::to_string(names.size()) +
           " names for " + std::to_string(mdims[1]) + " columns");
  std::array<std::size_t, kMeasureCount> column{};
  for (int k = 0; k < kMeasureCount; ++k) {
    const std::string_view want = measure_names()[std::size_t(k)];
    const auto it = std::find(names.begin(), names.end(), want);
    if (it == names.end()) r.fail("dataset '/cells/measures' lacks measure '" + std::string(want) + "'");
    column[std::size_t(k)] = std::size_t(it - names.begin());
  }

  const std::int64_t oc = g.orientation_count, voxels = g.voxel_count();
  map.cells.resize(std::size_t(n));
  const std::size_t mc = mdims[1];
  for (std::size_t i = 0; i < std::size_t(n); ++i) {
    MapCell& c = map.cells[i];
    c.cell_id = ids[i];
    if (i > 0 && ids[i] <= ids[i - 1]) r.fail("dataset '/cells/cell_id' is not strictly ascending");
    if (voxel[i] < 0 || voxel[i] >= voxels) r.fail("dataset '/cells/voxel' has a voxel outside the grid");
    if (orientation[i] < 0 || orientation[i] >= oc)
      r.fail("dataset '/cells/orientation' has an orientation outside 0.." + std::to_string(oc - 1));
    if (ids[i] != voxel[i] * oc + orientation[i])
      r.fail("cell " + std::to_string(ids[i]) + ": cell_id != voxel * orientation_count + orientation");
    c.position = Eigen::Vector3d(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
    c.rotation = Eigen::Quaterniond(quat[4 * i], quat[4 * i + 1], quat[4 * i + 2], quat[4 * i + 3]);
    for (int k = 0; k < kMeasureCount; ++k) c.measures[std::size_t(k)] = meas[i * mc + column[std::size_t(k)]];
    c.finger_support.assign(support.begin() + std::ptrdiff_t(i * std::size_t(f)),
                            support.begin() + std::ptrdiff_t((i + 1) * std::size_t(f)));
    c.finger_travel.assign(travel.begin() + std::ptrdiff_t(i * std::size_t(f)),
                           travel.begin() + std::ptrdiff_t((i + 1) * std::size_t(f)));
    c.unobserved = unobserved.empty() ? 0 : unobserved[i];
  }

  // Metadata.
  r.group("/metadata");
  {
    H5::DataSet ds = r.dataset("/metadata/gripper_yaml");
    if (ds.getTypeClass() != H5T_STRING || ds.getSpace().getSimpleExtentNpoints() != 1)
      r.fail("dataset '/metadata/gripper_yaml' is not a single string");
    ds.read(map.gripper_yaml, ds.getStrType());
  }
  {
    const auto m4 = r.get_array<double>("/metadata/input_from_object", P::NATIVE_DOUBLE, 2, 4, 4);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) map.input_from_object(i, j) = m4[std::size_t(4 * i + j)];
  }
  {
    hsize_t wd[2];
    const auto w = r.get_array<double>("/metadata/weights", P::NATIVE_DOUBLE, 1, -1, -1, wd);
    const auto wnames = r.get_strings(r.dataset("/metadata/weights"), "/metadata/weights", "names");
    if (wnames.size() != w.size())
      r.fail("attribute 'names' on '/metadata/weights' has " + std::to_string(wnames.size()) +
             " names for " + std::to_string(w.size()) + " weights");
    for (int k = 0; k < kMeasureCount; ++k) {
      const std::string_view want = measure_names()[std::size_t(k)];
      const auto it = std::find(wnames.begin(), wnames.end(), want);
      if (it == wnames.end()) r.fail("dataset '/metadata/weights' lacks measure '" + std::string(want) + "'");
      map.weights.weights[std::size_t(k)] = w[std::size_t(it - wnames.begin())];
    }
  }
  {
    const H5::Group counts = r.group("/metadata/counts");
    const std::string where = "/metadata/counts";
    map.counts.cells_in_grid = r.get_number<std::int64_t>(counts, where, "cells_in_grid", P::NATIVE_INT64);
    map.counts.cells_evaluated = r.get_number<std::int64_t>(counts, where, "cells_evaluated", P::NATIVE_INT64);
    map.counts.cells_collision_free =
        r.get_number<std::int64_t>(counts, where, "cells_collision_free", P::NATIVE_INT64);
    map.counts.cells_graspable = r.get_number<std::int64_t>(counts, where, "cells_graspable", P::NATIVE_INT64);
    map.timings = r.get_all_numbers(r.group("/metadata/timings"), "/metadata/timings");
    map.parameters = r.get_all_numbers(r.group("/metadata/parameters"), "/metadata/parameters");
  }
  return map;
}

}  // namespace

GraspMap read_map(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw Error(path + ": cannot open: " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw Error(path + ": cannot open: it is a folder");
  std::lock_guard<std::mutex> lock(hdf5_mutex());
  H5::Exception::dontPrint();
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 <= 0) throw Error(path + ": not an HDF5 file (or truncated)");
  H5::H5File file;
  try {
    file.openFile(path, H5F_ACC_RDONLY);
  } catch (const H5::Exception&) {
    throw Error(path + ": not an HDF5 file (or truncated)");
  }
  try {
    return read_contents(path, file);
  } catch (const H5::Exception& e) {
    throw Error(path + ": malformed map: " + h5_reason(e) + " (the file may be truncated)");
  }
}

}  // namespace graspmap
