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

#include "common/messages.hpp"
#include "graspmap/error.hpp"
#include "graspmap/map.hpp"
#include "graspmap/map_io.hpp"
#include "graspmap/so3_grid.hpp"
#include "io/file_type.hpp"
#include "io/map_hdf5.hpp"

namespace graspmap {
namespace {

using map_hdf5::Handle;
using map_hdf5::kFormat;
using map_hdf5::kFormatVersion;

// ---------------------------------------------------------------------------------------------
// Reading (HDF5 C API, as map_write.cpp)
// ---------------------------------------------------------------------------------------------

/// An HDF5 call failed where a well-formed file gives no failure (a damaged file); read_map
/// reports it as "malformed map: <detail> (the file may be truncated)". The details are the
/// ones the HDF5 C++ API gave for the same calls, which this reader used before.
struct Malformed {
  const char* detail;
};

[[noreturn]] void malformed(const char* detail) { throw Malformed{detail}; }

/// `id` as a Handle, or Malformed{detail} when the call that returned it failed.
Handle opened(hid_t id, Handle::Close close, const char* detail) {
  return Handle::checked(id, close, [&] { malformed(detail); });
}

Handle attribute_type(hid_t a) { return opened(H5Aget_type(a), H5Tclose, "H5Aget_type failed"); }
Handle attribute_space(hid_t a) { return opened(H5Aget_space(a), H5Sclose, "H5Aget_space failed"); }
Handle dataset_type(hid_t ds) { return opened(H5Dget_type(ds), H5Tclose, "H5Dget_type failed"); }
Handle dataset_space(hid_t ds) { return opened(H5Dget_space(ds), H5Sclose, "H5Dget_space failed"); }

H5T_class_t type_class(const Handle& type) {
  const H5T_class_t c = H5Tget_class(type.get());
  if (c == H5T_NO_CLASS) malformed("H5Tget_class returns H5T_NO_CLASS");
  return c;
}

bool is_numeric(H5T_class_t c) { return c == H5T_INTEGER || c == H5T_FLOAT; }

hssize_t point_count(const Handle& space) {
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0)
    malformed(
        "H5Sget_simple_extent_npoints returns negative value for the number of elements in the dataspace");
  return n;
}

/// The one string of an attribute or dataset whose (string) datatype is `type`, variable- or
/// fixed-length (up to its first NUL, as before). `read(buffer)` is H5Aread or H5Dread of it
/// in `type`; `vlen_failure` and `fixed_failure` name a failed read.
template <class Read>
std::string read_string(const Handle& type, const Read& read, const char* vlen_failure,
                        const char* fixed_failure) {
  const htri_t variable = H5Tis_variable_str(type.get());
  if (variable < 0) malformed("H5Tis_variable_str failed");
  if (variable > 0) {
    char* p = nullptr;
    if (read(static_cast<void*>(&p)) < 0) malformed(vlen_failure);
    const std::unique_ptr<char, herr_t (*)(void*)> owned(p, H5free_memory);
    return p ? std::string(p) : std::string();
  }
  const std::size_t size = H5Tget_size(type.get());
  if (size == 0) malformed("H5Tget_size failed");
  std::vector<char> buf(size + 1, '\0');
  if (read(static_cast<void*>(buf.data())) < 0) malformed(fixed_failure);
  return std::string(buf.data());
}

class Reader {
 public:
  Reader(const std::string& path, hid_t file) : path_(path), file_(file) {}

  [[noreturn]] void fail(const std::string& what) const { throw Error(path_ + ": " + what); }

  bool exists(const std::string& object_path) const {
    // H5Lexists needs every intermediate link to exist: walk the path.
    if (object_path == "/") return true;
    std::string sofar;
    std::size_t pos = 1;
    while (pos <= object_path.size()) {
      const std::size_t next = std::min(object_path.find('/', pos), object_path.size());
      sofar = object_path.substr(0, next);
      if (H5Lexists(file_, sofar.c_str(), H5P_DEFAULT) <= 0) return false;
      pos = next + 1;
    }
    return true;
  }

  Handle group(const std::string& p) const {
    if (!exists(p)) fail("missing group '" + p + "'");
    return Handle::checked(H5Gopen2(file_, p.c_str(), H5P_DEFAULT), H5Gclose,
                           [&] { fail("'" + p + "' is not a group"); });
  }

  Handle dataset(const std::string& p) const {
    if (!exists(p)) fail("missing dataset '" + p + "'");
    Handle ds = Handle::checked(H5Dopen2(file_, p.c_str(), H5P_DEFAULT), H5Dclose,
                                [&] { fail("'" + p + "' is not a dataset"); });
    require_filters(ds, p);
    return ds;
  }

  /// Refuses a dataset compressed with a mandatory filter this HDF5 library lacks (it would fail
  /// to read as if the file were damaged). An optional one may have been skipped when writing.
  void require_filters(const Handle& ds, const std::string& p) const {
    const Handle dcpl = opened(H5Dget_create_plist(ds.get()), H5Pclose, "H5Dget_create_plist failed");
    const int n = H5Pget_nfilters(dcpl.get());
    for (int i = 0; i < n; ++i) {
      unsigned flags = 0, config = 0;
      std::size_t values = 0;
      char name[64] = "";
      const H5Z_filter_t id =
          H5Pget_filter2(dcpl.get(), unsigned(i), &flags, &values, nullptr, sizeof name, name, &config);
      if (id < 0) malformed("H5Pget_filter2 failed");
      if ((flags & H5Z_FLAG_OPTIONAL) || H5Zfilter_avail(id) > 0) continue;
      name[sizeof name - 1] = '\0';
      fail("dataset '" + p + "' is compressed with HDF5 filter " + std::to_string(id) +
           (name[0] ? " " + detail::quote(name) : std::string()) +
           ", which this HDF5 library lacks (install its filter plugin, see HDF5_PLUGIN_PATH)");
    }
  }

  static bool has_attribute(const Handle& obj, const std::string& name) {
    const htri_t e = H5Aexists(obj.get(), name.c_str());
    if (e < 0) malformed("H5Aexists failed");
    return e > 0;
  }

  Handle attribute(const Handle& obj, const std::string& where, const std::string& name) const {
    if (!has_attribute(obj, name)) fail("missing attribute '" + name + "' on '" + where + "'");
    return opened(H5Aopen(obj.get(), name.c_str(), H5P_DEFAULT), H5Aclose, "H5Aopen failed");
  }

  static std::string label(const std::string& where, const std::string& name) {
    return "attribute '" + name + "' on '" + where + "'";
  }

  std::string get_string(const Handle& obj, const std::string& where, const std::string& name) const {
    const Handle a = attribute(obj, where, name);
    const Handle type = attribute_type(a.get());
    if (type_class(type) != H5T_STRING) fail(label(where, name) + " is not a string");
    if (point_count(attribute_space(a.get())) != 1) fail(label(where, name) + " is not a single string");
    return read_string(
        type, [&](void* buf) { return H5Aread(a.get(), type.get(), buf); }, "H5Aread failed",
        "H5Aread failed");
  }

  /// Numeric attribute with `count` elements (1 for a scalar), converted to T (`mem_type`).
  template <class T>
  std::vector<T> get_numbers(const Handle& obj, const std::string& where, const std::string& name,
                             hid_t mem_type, hssize_t count) const {
    const Handle a = attribute(obj, where, name);
    if (!is_numeric(type_class(attribute_type(a.get())))) fail(label(where, name) + " is not numeric");
    const hssize_t have = point_count(attribute_space(a.get()));
    if (have != count)
      fail(label(where, name) + " must have " + std::to_string(count) + " value(s), has " +
           std::to_string(have));
    std::vector<T> v(static_cast<std::size_t>(count));
    if (H5Aread(a.get(), mem_type, v.data()) < 0) malformed("H5Aread failed");
    return v;
  }

  template <class T>
  T get_number(const Handle& obj, const std::string& where, const std::string& name, hid_t mem_type) const {
    return get_numbers<T>(obj, where, name, mem_type, 1)[0];
  }

  /// A string-array attribute (variable- or fixed-length strings).
  std::vector<std::string> get_strings(const Handle& obj, const std::string& where,
                                       const std::string& name) const {
    const Handle a = attribute(obj, where, name);
    const Handle ft = attribute_type(a.get());
    if (type_class(ft) != H5T_STRING) fail(label(where, name) + " is not a string array");
    const Handle space = attribute_space(a.get());
    const hssize_t n = point_count(space);
    std::vector<std::string> out;
    if (n <= 0) return out;
    const htri_t variable = H5Tis_variable_str(ft.get());
    if (variable < 0) malformed("H5Tis_variable_str returns negative value");
    if (variable > 0) {
      std::vector<char*> ptrs(std::size_t(n), nullptr);
      const Handle mt = opened(H5Tcopy(H5T_C_S1), H5Tclose, "H5Tcopy failed");
      if (H5Tset_size(mt.get(), H5T_VARIABLE) < 0) malformed("H5Tset_size failed");
      const H5T_cset_t cset = H5Tget_cset(ft.get());
      if (cset == H5T_CSET_ERROR) malformed("H5Tget_cset failed");
      if (H5Tset_cset(mt.get(), cset) < 0) malformed("H5Tset_cset failed");
      if (H5Aread(a.get(), mt.get(), ptrs.data()) < 0) malformed("H5Aread failed");
      for (char* p : ptrs) out.emplace_back(p ? p : "");
      H5Dvlen_reclaim(mt.get(), space.get(), H5P_DEFAULT, ptrs.data());
    } else {
      const std::size_t len = H5Tget_size(ft.get());
      if (len == 0) malformed("H5Tget_size returns invalid datatype size");
      std::vector<char> buf(std::size_t(n) * len);
      if (H5Aread(a.get(), ft.get(), buf.data()) < 0) malformed("H5Aread failed");
      for (hssize_t i = 0; i < n; ++i) {
        const char* p = buf.data() + std::size_t(i) * len;
        out.emplace_back(p, strnlen(p, len));
      }
    }
    return out;
  }

  /// Reads a rank-`rank` numeric dataset; checks rows (when >= 0) and columns (when >= 0).
  template <class T>
  std::vector<T> get_array(const std::string& p, hid_t mem_type, int rank, hssize_t rows, hssize_t cols,
                           hsize_t* out_dims = nullptr) const {
    const Handle ds = dataset(p);
    if (!is_numeric(type_class(dataset_type(ds.get())))) fail("dataset '" + p + "' is not numeric");
    const Handle space = dataset_space(ds.get());
    const int have = H5Sget_simple_extent_ndims(space.get());
    if (have < 0)
      malformed("H5Sget_simple_extent_ndims returns negative value for dimensionality of the dataspace");
    if (have != rank)
      fail("dataset '" + p + "' must have " + std::to_string(rank) + " dimension(s), has " +
           std::to_string(have));
    hsize_t dims[2] = {0, 0};
    if (H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0)
      malformed("H5Sget_simple_extent_dims returns negative number of dimensions");
    if (rows >= 0 && dims[0] != hsize_t(rows))
      fail("dataset '" + p + "' has " + std::to_string(dims[0]) + " rows, expected " + std::to_string(rows));
    if (rank == 2 && cols >= 0 && dims[1] != hsize_t(cols))
      fail("dataset '" + p + "' has " + std::to_string(dims[1]) + " columns, expected " +
           std::to_string(cols));
    if (out_dims) {
      out_dims[0] = dims[0];
      out_dims[1] = rank == 2 ? dims[1] : 1;
    }
    const hsize_t total = dims[0] * (rank == 2 ? dims[1] : 1);
    std::vector<T> v(total);
    if (total > 0 && H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
      malformed("H5Dread failed");
    return v;
  }

  /// The single string of a dataset.
  std::string get_string_dataset(const std::string& p) const {
    const Handle ds = dataset(p);
    const Handle type = dataset_type(ds.get());
    if (type_class(type) != H5T_STRING || point_count(dataset_space(ds.get())) != 1)
      fail("dataset '" + p + "' is not a single string");
    return read_string(
        type, [&](void* buf) { return H5Dread(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf); },
        "H5Dread failed for variable length string", "H5Dread failed for fixed length string");
  }

  /// Every (numeric) attribute of a group, by name.
  std::map<std::string, double> get_all_numbers(const Handle& g, const std::string& where) const {
#if H5_VERSION_GE(1, 12, 0)
    H5O_info2_t info;
    const herr_t status = H5Oget_info3(g.get(), &info, H5O_INFO_NUM_ATTRS);
#else
    H5O_info_t info;
    const herr_t status = H5Oget_info2(g.get(), &info, H5O_INFO_NUM_ATTRS);
#endif
    if (status < 0) malformed("H5Oget_info failed");
    std::map<std::string, double> out;
    const int n = static_cast<int>(info.num_attrs);
    for (int i = 0; i < n; ++i) {
      std::string name;
      {
        const Handle a = Handle::checked(
            H5Aopen_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, hsize_t(i), H5P_DEFAULT, H5P_DEFAULT),
            H5Aclose, [&] { fail("cannot read the attributes of '" + where + "'"); });
        const ssize_t len = H5Aget_name(a.get(), 0, nullptr);
        name.assign(len > 0 ? std::size_t(len) : 0, '\0');
        if (len > 0) H5Aget_name(a.get(), std::size_t(len) + 1, name.data());
      }
      out[name] = get_number<double>(g, where, name, H5T_NATIVE_DOUBLE);
    }
    return out;
  }

 private:
  const std::string& path_;
  hid_t file_;
};

GraspMap read_contents(const std::string& path, hid_t file) {
  const Reader r(path, file);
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
  if (!(g.resolution > 0) || !std::isfinite(g.resolution))
    r.fail("attribute 'resolution' on '/grid' must be > 0");
  if (g.orientation_count <= 0) r.fail("attribute 'orientation_count' on '/grid' must be > 0");
  r.get_array<double>("/grid/orientations", H5T_NATIVE_DOUBLE, 2, g.orientation_count, 4);

  // Cells.
  r.group("/cells");
  const std::vector<std::int64_t> ids =
      r.get_array<std::int64_t>("/cells/cell_id", H5T_NATIVE_INT64, 1, -1, -1);
  const hssize_t n = hssize_t(ids.size());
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
    const unsigned limit = map.finger_count >= 8 ? 256u : (1u << map.finger_count);
    for (std::uint8_t u : unobserved)
      if (u >= limit)
        r.fail("dataset '/cells/unobserved' has bits for fingers beyond finger_count = " +
               std::to_string(map.finger_count));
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
    if (i > 0 && ids[i] <= ids[i - 1]) r.fail("dataset '/cells/cell_id' is not strictly ascending");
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
  }

  // Metadata.
  r.group("/metadata");
  map.gripper_yaml = r.get_string_dataset("/metadata/gripper_yaml");
  {
    const auto m4 = r.get_array<double>("/metadata/input_from_object", H5T_NATIVE_DOUBLE, 2, 4, 4);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) map.input_from_object(i, j) = m4[std::size_t(4 * i + j)];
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
    return read_contents(path, file.get());
  } catch (const Malformed& e) {
    throw Error(path + ": malformed map: " + e.detail + " (the file may be truncated)");
  }
}

}  // namespace graspmap
