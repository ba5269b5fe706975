// Writing graspability maps to HDF5 (layout: docs/map-format.md; keep the two in step).
#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "common/progress.hpp"
#include "graspmap/atomic_file.hpp"
#include "graspmap/error.hpp"
#include "graspmap/map.hpp"
#include "graspmap/map_io.hpp"
#include "graspmap/so3_grid.hpp"
#include "io/map_checks.hpp"
#include "io/map_hdf5.hpp"

namespace graspmap {
namespace {

using map_hdf5::Handle;
using map_hdf5::kFormat;
using map_hdf5::kFormatVersion;
constexpr int kDeflateLevel = 4;
constexpr std::size_t kChunkBytes = 1 << 18;  // ~256 KiB per chunk

// ---------------------------------------------------------------------------------------------
// Writing (HDF5 C API: its handles close silently, where the C++ API's destructors print to
// stderr when a close fails; map_read.cpp reads with the same API)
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

/// `id` as a Handle, or a WriteFailure for `what` when the call that returned it failed.
Handle made(hid_t id, Handle::Close close, const std::string& what) {
  return Handle::checked(id, close, [&] { write_failed(what); });
}

void check(herr_t status, const std::string& what) {
  if (status < 0) write_failed(what);
}

Handle vlen_string_type() {
  Handle t = made(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  check(H5Tset_size(t.get(), H5T_VARIABLE), "string type");
  check(H5Tset_cset(t.get(), H5T_CSET_UTF8), "string type");
  return t;
}

Handle scalar_space() { return made(H5Screate(H5S_SCALAR), H5Sclose, "dataspace"); }

Handle simple_space(const std::vector<hsize_t>& dims) {
  return made(H5Screate_simple(int(dims.size()), dims.data(), nullptr), H5Sclose, "dataspace");
}

Handle create_group(hid_t parent, const char* name) {
  return made(H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
              std::string("creating group '") + name + "'");
}

void put_attribute(hid_t obj, const char* name, hid_t file_type, hid_t mem_type, hid_t space,
                   const void* data) {
  const std::string what = std::string("writing attribute '") + name + "'";
  const Handle a = made(H5Acreate2(obj, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, what);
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
  ptrs.reserve(values.size());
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
/// chunks of whole rows, about 256 KiB each) when `progress` is given and it holds at least one
/// element; then written 4 chunks at a time, each slab's bytes reported to `progress`.
template <class T>
Handle put_dataset(hid_t parent, const char* name, hid_t file_type, hid_t mem_type,
                   const std::vector<hsize_t>& dims, const T* data, detail::Progress* progress) {
  const bool compress = progress != nullptr;
  const std::string what = std::string("writing dataset '") + name + "'";
  const Handle space = simple_space(dims);
  hsize_t elements = 1;
  for (hsize_t d : dims) elements *= d;
  const Handle plist = made(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, what);
  const hsize_t cols = dims.size() > 1 ? dims[1] : 1;
  hsize_t rows = 0;  // per chunk
  if (compress && elements > 0) {
    rows = std::max<hsize_t>(1, kChunkBytes / (cols * sizeof(T)));
    rows = std::min(rows, dims[0]);
    std::vector<hsize_t> chunk = dims;
    chunk[0] = rows;
    check(H5Pset_chunk(plist.get(), int(chunk.size()), chunk.data()), what);
    check(H5Pset_shuffle(plist.get()), what);
    check(H5Pset_deflate(plist.get(), kDeflateLevel), what);
  }
  Handle ds = made(H5Dcreate2(parent, name, file_type, space.get(), H5P_DEFAULT, plist.get(), H5P_DEFAULT),
                   H5Dclose, what);
  if (elements == 0) return ds;
  if (!compress) {
    check(H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), what);
    return ds;
  }
  // Whole chunks per slab, so that each chunk is compressed once, as by a single write.
  const hsize_t slab = 4 * rows;
  for (hsize_t r0 = 0; r0 < dims[0]; r0 += slab) {
    std::vector<hsize_t> start(dims.size(), 0), count = dims;
    start[0] = r0;
    count[0] = std::min(slab, dims[0] - r0);
    check(H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
          what);
    const Handle memory = simple_space(count);
    check(H5Dwrite(ds.get(), mem_type, memory.get(), space.get(), H5P_DEFAULT, data + r0 * cols), what);
    progress->add(std::int64_t(count[0] * cols * sizeof(T)));
    progress->check();
  }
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
  const auto refuse = [&](const std::string& problem) { throw Error(path + ": cannot write: " + problem); };
  if (const std::string problem = map_checks::grid_problem(g); !problem.empty()) refuse(problem);
  if (map.finger_count < 0) throw Error(path + ": cannot write: finger_count must be >= 0");
  std::vector<const MapCell*> cells;
  cells.reserve(map.cells.size());
  for (const MapCell& c : map.cells) cells.push_back(&c);
  const auto by_id = [](const MapCell* a, const MapCell* b) { return a->cell_id < b->cell_id; };
  if (!std::is_sorted(cells.begin(), cells.end(), by_id)) std::stable_sort(cells.begin(), cells.end(), by_id);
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
    if (const std::string problem = map_checks::cell_problem(c, map.finger_count); !problem.empty())
      refuse(problem);
  }
  if (const std::string problem = map_checks::metadata_problem(map); !problem.empty()) refuse(problem);
  if (map.viewpoint && !map.viewpoint->allFinite())
    throw Error(path + ": cannot write: the viewpoint is not finite");
  if (map.support && !map.support->valid())
    throw Error(path + ": cannot write: the support plane needs a finite unit normal and a finite offset");
  return cells;
}

/// Bytes of the cell datasets (what write_map reports): cell_id, voxel, orientation, position,
/// quaternion, measures, finger_support, finger_travel, unobserved.
std::int64_t cell_data_bytes(const GraspMap& map, std::size_t cells) {
  const std::size_t row = 8 + 8 + 4 + 3 * 8 + 4 * 8 + std::size_t(kMeasureCount) * 8 +
                          std::size_t(map.finger_count) * (4 + 4) + 1;
  return std::int64_t(cells * row);
}

void write_contents(hid_t file, const GraspMap& map, const std::vector<const MapCell*>& cells,
                    detail::Progress& progress) {
  const GridSpec& g = map.grid;
  const std::vector<std::string> names = measure_name_list();
  const hsize_t n = cells.size(), m = names.size(), f = hsize_t(map.finger_count);
  const hid_t I32 = H5T_STD_I32LE, I64 = H5T_STD_I64LE, F32 = H5T_IEEE_F32LE, F64 = H5T_IEEE_F64LE;
  const hid_t NI32 = H5T_NATIVE_INT32, NI64 = H5T_NATIVE_INT64, NF32 = H5T_NATIVE_FLOAT,
              NF64 = H5T_NATIVE_DOUBLE;

  {
    const Handle root = made(H5Gopen2(file, "/", H5P_DEFAULT), H5Gclose, "opening '/'");
    const hid_t r = root.get();
    put_string(r, "format", kFormat);
    put_scalar(r, "format_version", I32, NI32, std::int32_t(kFormatVersion));
    put_string(r, "version", map.version);
    put_string(r, "method", to_string(map.method));
    put_string(r, "gripper_name", map.gripper_name);
    put_string(r, "input_file", map.input_file);
    put_string(r, "input_hash", map.input_hash);
    put_scalar(r, "finger_count", I32, NI32, std::int32_t(map.finger_count));
    put_scalar(r, "object_points", I64, NI64, std::int64_t(map.object_points));
    put_scalar(r, "object_radius", F64, NF64, map.object_radius);
    put_string(r, "quaternion_order", "wxyz");
    if (map.observation != Observation::Unknown) put_string(r, "observation", to_string(map.observation));
    if (map.viewpoint)
      put_vector(r, "viewpoint", F64, NF64,
                 std::vector<double>{map.viewpoint->x(), map.viewpoint->y(), map.viewpoint->z()});
    if (map.support) {
      const SupportPlane& s = *map.support;
      put_vector(r, "support_plane", F64, NF64,
                 std::vector<double>{s.normal.x(), s.normal.y(), s.normal.z(), s.offset});
    }
  }
  {
    const Handle grid = create_group(file, "/grid");
    put_vector(grid.get(), "origin", F64, NF64,
               std::vector<double>{g.origin.x(), g.origin.y(), g.origin.z()});
    put_scalar(grid.get(), "resolution", F64, NF64, g.resolution);
    put_vector(grid.get(), "dims", I32, NI32, std::vector<std::int32_t>{g.dims.x(), g.dims.y(), g.dims.z()});
    put_scalar(grid.get(), "orientation_count", I32, NI32, std::int32_t(g.orientation_count));
    const std::vector<Eigen::Quaterniond> rots = orientation_grid(g.orientation_count);
    std::vector<double> q;
    q.reserve(rots.size() * 4);
    for (const Eigen::Quaterniond& rot : rots) q.insert(q.end(), {rot.w(), rot.x(), rot.y(), rot.z()});
    put_dataset(grid.get(), "orientations", F64, NF64, {rots.size(), 4}, q.data(), nullptr);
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
      put_dataset(c, "cell_id", I64, NI64, {n}, id.data(), &progress);
      put_dataset(c, "voxel", I64, NI64, {n}, voxel.data(), &progress);
      put_dataset(c, "orientation", I32, NI32, {n}, orientation.data(), &progress);
    }
    {
      std::vector<double> pos, quat, meas;
      pos.reserve(n * 3);
      quat.reserve(n * 4);
      meas.reserve(n * m);
      for (const MapCell* cell : cells) {
        pos.insert(pos.end(), {cell->position.x(), cell->position.y(), cell->position.z()});
        quat.insert(quat.end(),
                    {cell->rotation.w(), cell->rotation.x(), cell->rotation.y(), cell->rotation.z()});
        meas.insert(meas.end(), cell->measures.begin(), cell->measures.end());
      }
      put_dataset(c, "position", F64, NF64, {n, 3}, pos.data(), &progress);
      put_dataset(c, "quaternion", F64, NF64, {n, 4}, quat.data(), &progress);
      const Handle ms = put_dataset(c, "measures", F64, NF64, {n, m}, meas.data(), &progress);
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
      put_dataset(c, "finger_support", I32, NI32, {n, f}, support.data(), &progress);
      put_dataset(c, "finger_travel", F32, NF32, {n, f}, travel.data(), &progress);
      std::vector<std::uint8_t> unobserved(n);
      for (hsize_t i = 0; i < n; ++i) unobserved[i] = cells[i]->unobserved;
      put_dataset(c, "unobserved", H5T_STD_U8LE, H5T_NATIVE_UINT8, {n}, unobserved.data(), &progress);
    }
  }
  {
    const Handle md = create_group(file, "/metadata");
    {
      const Handle t = vlen_string_type();
      const Handle space = scalar_space();
      const Handle ds = made(
          H5Dcreate2(md.get(), "gripper_yaml", t.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
          H5Dclose, "writing dataset 'gripper_yaml'");
      const char* p = map.gripper_yaml.c_str();
      check(H5Dwrite(ds.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &p), "writing dataset 'gripper_yaml'");
    }
    const std::vector<double> m4 = row_major(map.input_from_object);
    put_dataset(md.get(), "input_from_object", F64, NF64, {4, 4}, m4.data(), nullptr);
    const Handle w = put_dataset(md.get(), "weights", F64, NF64, {m}, map.weights.weights.data(), nullptr);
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

}  // namespace

void write_map(const GraspMap& map, const std::string& path, const ProgressFn& progress_fn) {
  const std::vector<const MapCell*> cells = checked_cells(map, path);
  detail::Progress progress(progress_fn, ProgressStage::Writing, cell_data_bytes(map, cells.size()));
  AtomicFile out(path);  // throws (naming path) when the folder is missing
  // The file is built in memory (HDF5 "core" driver, no backing store) and written out by
  // AtomicFile: disk errors (full disk, quota, size limit) then surface as plain write errors
  // with their reason, and never leave HDF5 with a half-closed file.
  std::vector<char> image;
  {
    const map_hdf5::Lock hdf5;
    try {
      const Handle fapl = made(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access properties");
      check(H5Pset_fapl_core(fapl.get(), std::size_t(8) << 20, 0), "in-memory file driver");
      Handle file = made(H5Fcreate(out.temp_path().c_str(), H5F_ACC_EXCL, H5P_DEFAULT, fapl.get()), H5Fclose,
                         "creating the file in memory");
      write_contents(file.get(), map, cells, progress);
      check(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), "flushing the file");
      const ssize_t size = H5Fget_file_image(file.get(), nullptr, 0);
      if (size < 0) write_failed("getting the file image");
      image.resize(std::size_t(size));
      if (H5Fget_file_image(file.get(), image.data(), image.size()) != size)
        write_failed("getting the file image");
      if (file.close() < 0) write_failed("closing the file");  // the final close flushes everything
    } catch (const WriteFailure& e) {
      throw Error(path + ": cannot write: " + e.what);
    }
  }
  out.write(std::string_view(image.data(), image.size()));
  out.commit();
  progress.finish();
}

}  // namespace graspmap
