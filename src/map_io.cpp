// HDF5 storage of graspability maps. The layout is documented in docs/map-format.md; keep the
// two in step. HDF5 (this build) is not thread-safe, so every call into it holds hdf5_mutex().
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

#include "atomic_file.hpp"
#include "graspmap/error.hpp"
#include "graspmap/map.hpp"
#include "graspmap/so3_grid.hpp"

namespace graspmap {
namespace {

constexpr const char* kFormat = "graspmap-map";
constexpr int kFormatVersion = 1;
constexpr int kDeflateLevel = 4;
constexpr std::size_t kChunkBytes = 1 << 18;  // ~256 KiB per chunk

std::mutex& hdf5_mutex() {
  static std::mutex m;
  return m;
}

// ---------------------------------------------------------------------------------------------
// Writing (HDF5 C API: its handles close silently, where the C++ API's destructors print to
// stderr when a close fails)
// ---------------------------------------------------------------------------------------------

/// Thrown inside the writer; write_map turns it into graspmap::Error naming the file.
struct WriteFailure {
  std::string what;
};

/// The deepest message on HDF5's error stack (the actual cause), or "".
std::string h5_stack_message() {
  std::string out;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned, const H5E_error2_t* e, void* data) -> herr_t {
        if (e && e->desc && *e->desc) *static_cast<std::string*>(data) = e->desc;
        return 0;
      },
      &out);
  return out;
}

[[noreturn]] void write_failed(const std::string& what) {
  const std::string cause = h5_stack_message();
  throw WriteFailure{cause.empty() ? what : what + ": " + cause};
}

/// An HDF5 identifier closed on scope exit (errors ignored: the write has failed already).
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
    if (id_ < 0) write_failed(what);
  }
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle& operator=(Handle&&) = delete;
  hid_t get() const { return id_; }
  /// Closes now, reporting failure (the final close of the file flushes everything).
  void close(const std::string& what) {
    const hid_t id = id_;
    id_ = -1;
    if (close_(id) < 0) write_failed(what);
  }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void check(herr_t status, const std::string& what) {
  if (status < 0) write_failed(what);
}

Handle vlen_string_type() {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  check(H5Tset_size(t.get(), H5T_VARIABLE), "string type");
  check(H5Tset_cset(t.get(), H5T_CSET_UTF8), "string type");
  return t;
}

Handle scalar_space() { return Handle(H5Screate(H5S_SCALAR), H5Sclose, "dataspace"); }

Handle simple_space(const std::vector<hsize_t>& dims) {
  return Handle(H5Screate_simple(int(dims.size()), dims.data(), nullptr), H5Sclose, "dataspace");
}

Handle create_group(hid_t parent, const char* name) {
  return Handle(H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                std::string("creating group '") + name + "'");
}

void put_attribute(hid_t obj, const char* name, hid_t file_type, hid_t mem_type, hid_t space,
                   const void* data) {
  const std::string what = std::string("writing attribute '") + name + "'";
  Handle a(H5Acreate2(obj, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, what);
  check(H5Awrite(a.get(), mem_type, data), what);
}

void put_string(hid_t obj, const char* name, const std::string& value) {
  const Handle t = vlen_string_type();
  const Handle space = scalar_space();
  const char* p = value.c_str();
  put_attribute(obj, name, t.get(), t.get(), space.get(), &p);
}

void put_strings(hid_t obj, const char* name, const std::vector<std::string>& values) {
  const Handle t = vlen_string_type();
  const Handle space = simple_space({values.size()});
  std::vector<const char*> ptrs;
  for (const std::string& v : values) ptrs.push_back(v.c_str());
  put_attribute(obj, name, t.get(), t.get(), space.get(), ptrs.data());
}

template <class T>
void put_scalar(hid_t obj, const char* name, hid_t file_type, hid_t mem_type, T value) {
  const Handle space = scalar_space();
  put_attribute(obj, name, file_type, mem_type, space.get(), &value);
}

template <class T>
void put_vector(hid_t obj, const char* name, hid_t file_type, hid_t mem_type, const std::vector<T>& values) {
  const Handle space = simple_space({values.size()});
  put_attribute(obj, name, file_type, mem_type, space.get(), values.data());
}

/// A dataset of shape dims (rank 1 or 2), row-major data. Compressed (shuffle + deflate 4,
/// chunks of whole rows, about 256 KiB each) when `compress` and it holds at least one element.
template <class T>
Handle put_dataset(hid_t parent, const char* name, hid_t file_type, hid_t mem_type,
                   const std::vector<hsize_t>& dims, const T* data, bool compress) {
  const std::string what = std::string("writing dataset '") + name + "'";
  const Handle space = simple_space(dims);
  hsize_t elements = 1;
  for (hsize_t d : dims) elements *= d;
  const Handle plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, what);
  if (compress && elements > 0) {
    const hsize_t cols = dims.size() > 1 ? dims[1] : 1;
    hsize_t rows = std::max<hsize_t>(1, kChunkBytes / (cols * sizeof(T)));
    rows = std::min(rows, dims[0]);
    std::vector<hsize_t> chunk = dims;
    chunk[0] = rows;
    check(H5Pset_chunk(plist.get(), int(chunk.size()), chunk.data()), what);
    check(H5Pset_shuffle(plist.get()), what);
    check(H5Pset_deflate(plist.get(), kDeflateLevel), what);
  }
  Handle ds(H5Dcreate2(parent, name, file_type, space.get(), H5P_DEFAULT, plist.get(), H5P_DEFAULT),
            H5Dclose, what);
  if (elements > 0) check(H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), what);
  return ds;
}

/// A matrix in row-major order (element [i][j] = m(i, j)).
std::vector<double> row_major(const Eigen::Matrix4d& m) {
  std::vector<double> out;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) out.push_back(m(i, j));
  return out;
}

std::vector<std::string> measure_name_list() {
  std::vector<std::string> names;
  for (std::string_view n : measure_names()) names.emplace_back(n);
  return names;
}

/// Checks the map before anything is written; returns the cells in cell_id order.
std::vector<const MapCell*> checked_cells(const GraspMap& map, const std::string& path) {
  const GridSpec& g = map.grid;
  if (!is_valid_orientation_count(g.orientation_count))
    throw Error(path + ": cannot write: grid orientation_count must be 72 * 8^l, got " +
                std::to_string(g.orientation_count));
  if ((g.dims.array() < 0).any()) throw Error(path + ": cannot write: grid dims must be >= 0");
  if (map.finger_count < 0) throw Error(path + ": cannot write: finger_count must be >= 0");
  std::vector<const MapCell*> cells;
  cells.reserve(map.cells.size());
  for (const MapCell& c : map.cells) cells.push_back(&c);
  const auto by_id = [](const MapCell* a, const MapCell* b) { return a->cell_id < b->cell_id; };
  if (!std::is_sorted(cells.begin(), cells.end(), by_id))
    std::stable_sort(cells.begin(), cells.end(), by_id);
  const std::int64_t limit = g.cell_count();
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const MapCell& c = *cells[i];
    if (c.cell_id < 0 || c.cell_id >= limit)
      throw Error(path + ": cannot write: cell_id " + std::to_string(c.cell_id) +
                  " is outside the grid (0.." + std::to_string(limit - 1) + ")");
    if (i > 0 && cells[i - 1]->cell_id == c.cell_id)
      throw Error(path + ": cannot write: cell_id " + std::to_string(c.cell_id) + " appears twice");
    if (c.finger_support.size() != std::size_t(map.finger_count) ||
        c.finger_travel.size() != std::size_t(map.finger_count))
      throw Error(path + ": cannot write: cell " + std::to_string(c.cell_id) + " has " +
                  std::to_string(c.finger_support.size()) + " finger_support and " +
                  std::to_string(c.finger_travel.size()) + " finger_travel values, expected " +
                  "finger_count = " + std::to_string(map.finger_count));
  }
  return cells;
}

void write_contents(hid_t file, const GraspMap& map, const std::vector<const MapCell*>& cells) {
  const GridSpec& g = map.grid;
  const std::vector<std::string> names = measure_name_list();
  const hsize_t n = cells.size(), m = names.size(), f = hsize_t(map.finger_count);
  const hid_t I32 = H5T_STD_I32LE, I64 = H5T_STD_I64LE, F32 = H5T_IEEE_F32LE, F64 = H5T_IEEE_F64LE;
  const hid_t NI32 = H5T_NATIVE_INT32, NI64 = H5T_NATIVE_INT64, NF32 = H5T_NATIVE_FLOAT,
              NF64 = H5T_NATIVE_DOUBLE;

  {
    const Handle root(H5Gopen2(file, "/", H5P_DEFAULT), H5Gclose, "opening '/'");
    const hid_t r = root.get();
    put_string(r, "format", kFormat);
    put_scalar(r, "format_version", I32, NI32, std::int32_t(kFormatVersion));
    put_string(r, "version", map.version);
    put_string(r, "method", map.method);
    put_string(r, "gripper_name", map.gripper_name);
    put_string(r, "input_file", map.input_file);
    put_string(r, "input_hash", map.input_hash);
    put_scalar(r, "finger_count", I32, NI32, std::int32_t(map.finger_count));
    put_scalar(r, "object_points", I64, NI64, std::int64_t(map.object_points));
    put_scalar(r, "object_radius", F64, NF64, map.object_radius);
    put_string(r, "quaternion_order", "wxyz");
  }
  {
    const Handle grid = create_group(file, "/grid");
    put_vector(grid.get(), "origin", F64, NF64, std::vector<double>{g.origin.x(), g.origin.y(), g.origin.z()});
    put_scalar(grid.get(), "resolution", F64, NF64, g.resolution);
    put_vector(grid.get(), "dims", I32, NI32, std::vector<std::int32_t>{g.dims.x(), g.dims.y(), g.dims.z()});
    put_scalar(grid.get(), "orientation_count", I32, NI32, std::int32_t(g.orientation_count));
    const std::vector<Eigen::Quaterniond> rots = hopf_grid(g.orientation_count);
    std::vector<double> q;
    q.reserve(rots.size() * 4);
    for (const Eigen::Quaterniond& rot : rots) q.insert(q.end(), {rot.w(), rot.x(), rot.y(), rot.z()});
    put_dataset(grid.get(), "orientations", F64, NF64, {rots.size(), 4}, q.data(), false);
  }
  {
    const Handle cg = create_group(file, "/cells");
    const hid_t c = cg.get();
    {
      std::vector<std::int64_t> id(n), voxel(n);
      std::vector<std::int32_t> orientation(n);
      for (hsize_t i = 0; i < n; ++i) {
        id[i] = cells[i]->cell_id;
        voxel[i] = id[i] / g.orientation_count;
        orientation[i] = std::int32_t(id[i] % g.orientation_count);
      }
      put_dataset(c, "cell_id", I64, NI64, {n}, id.data(), true);
      put_dataset(c, "voxel", I64, NI64, {n}, voxel.data(), true);
      put_dataset(c, "orientation", I32, NI32, {n}, orientation.data(), true);
    }
    {
      std::vector<double> pos, quat, meas;
      pos.reserve(n * 3);
      quat.reserve(n * 4);
      meas.reserve(n * m);
      for (const MapCell* cell : cells) {
        pos.insert(pos.end(), {cell->position.x(), cell->position.y(), cell->position.z()});
        quat.insert(quat.end(), {cell->rotation.w(), cell->rotation.x(), cell->rotation.y(), cell->rotation.z()});
        meas.insert(meas.end(), cell->measures.begin(), cell->measures.end());
      }
      put_dataset(c, "position", F64, NF64, {n, 3}, pos.data(), true);
      put_dataset(c, "quaternion", F64, NF64, {n, 4}, quat.data(), true);
      const Handle ms = put_dataset(c, "measures", F64, NF64, {n, m}, meas.data(), true);
      put_strings(ms.get(), "names", names);
    }
    {
      std::vector<std::int32_t> support;
      std::vector<float> travel;
      support.reserve(n * f);
      travel.reserve(n * f);
      for (const MapCell* cell : cells) {
        support.insert(support.end(), cell->finger_support.begin(), cell->finger_support.end());
        travel.insert(travel.end(), cell->finger_travel.begin(), cell->finger_travel.end());
      }
      put_dataset(c, "finger_support", I32, NI32, {n, f}, support.data(), true);
      put_dataset(c, "finger_travel", F32, NF32, {n, f}, travel.data(), true);
    }
  }
  {
    const Handle md = create_group(file, "/metadata");
    {
      const Handle t = vlen_string_type();
      const Handle space = scalar_space();
      const Handle ds(H5Dcreate2(md.get(), "gripper_yaml", t.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT,
                                 H5P_DEFAULT),
                      H5Dclose, "writing dataset 'gripper_yaml'");
      const char* p = map.gripper_yaml.c_str();
      check(H5Dwrite(ds.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &p), "writing dataset 'gripper_yaml'");
    }
    const std::vector<double> m4 = row_major(map.input_from_object);
    put_dataset(md.get(), "input_from_object", F64, NF64, {4, 4}, m4.data(), false);
    const Handle w = put_dataset(md.get(), "weights", F64, NF64, {m}, map.weights.weights.data(), false);
    put_strings(w.get(), "names", names);

    const Handle counts = create_group(md.get(), "counts");
    put_scalar(counts.get(), "cells_in_grid", I64, NI64, map.counts.cells_in_grid);
    put_scalar(counts.get(), "cells_evaluated", I64, NI64, map.counts.cells_evaluated);
    put_scalar(counts.get(), "cells_collision_free", I64, NI64, map.counts.cells_collision_free);
    put_scalar(counts.get(), "cells_graspable", I64, NI64, map.counts.cells_graspable);
    const Handle timings = create_group(md.get(), "timings");
    for (const auto& [k, v] : map.timings) put_scalar(timings.get(), k.c_str(), F64, NF64, v);
    const Handle params = create_group(md.get(), "parameters");
    for (const auto& [k, v] : map.parameters) put_scalar(params.get(), k.c_str(), F64, NF64, v);
  }
}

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
  map.method = r.get_string(root, "/", "method");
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

void write_map(const GraspMap& map, const std::string& path) {
  const std::vector<const MapCell*> cells = checked_cells(map, path);
  AtomicFile out(path);  // throws (naming path) when the folder is missing
  // The file is built in memory (HDF5 "core" driver, no backing store) and written out by
  // AtomicFile: disk errors (full disk, quota, size limit) then surface as plain write errors
  // with their reason, and never leave HDF5 with a half-closed file.
  std::vector<char> image;
  {
    std::lock_guard<std::mutex> lock(hdf5_mutex());
    H5::Exception::dontPrint();
    try {
      const Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access properties");
      check(H5Pset_fapl_core(fapl.get(), std::size_t(8) << 20, 0), "in-memory file driver");
      Handle file(H5Fcreate(out.temp_path().c_str(), H5F_ACC_EXCL, H5P_DEFAULT, fapl.get()), H5Fclose,
                  "creating the file in memory");
      write_contents(file.get(), map, cells);
      check(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), "flushing the file");
      const ssize_t size = H5Fget_file_image(file.get(), nullptr, 0);
      if (size < 0) write_failed("getting the file image");
      image.resize(std::size_t(size));
      if (H5Fget_file_image(file.get(), image.data(), image.size()) != size)
        write_failed("getting the file image");
      file.close("closing the file");
    } catch (const WriteFailure& e) {
      throw Error(path + ": cannot write: " + e.what);
    }
  }
  out.write(std::string_view(image.data(), image.size()));
  out.commit();
}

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
