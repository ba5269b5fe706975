// The HDF5 side of read_map (map_reader.hpp), on the HDF5 C API as map_write.cpp.
#include "io/map_reader.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>

#include "common/messages.hpp"
#include "graspmap/error.hpp"

namespace graspmap::map_hdf5 {
namespace {

// Sizes. A dataset's values come from the bytes it holds in the file (H5Dget_storage_size: its
// chunks, or its contiguous or compact block) through its filters. The maps graspmap writes use
// shuffle + deflate, and deflate never inflates more than 1032:1 (its longest match, 258 bytes,
// costs at least 2 bits); shuffle and fletcher32 do not compress. So before anything is
// allocated, a dataset is refused when
//   its declared bytes (elements x the file type's size) > kMaxInflation x its stored bytes, or
//   its stored bytes > the file's size,
// and so are the datasets read so far together when their declared bytes pass kMaxInflation x
// the file's size (their stored bytes are disjoint parts of the file). An attribute is stored
// uncompressed: its declared bytes may not pass the file's size. Every file graspmap writes
// passes (all its chunks are written: no chunk reads as a fill value without storage), and a
// file of 111 KB cannot make the reader allocate values for more than about 115 MB.
constexpr std::uint64_t kMaxInflation = 1032;

std::string bytes_text(long double bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024 && u < 6) {
    bytes /= 1024;
    ++u;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0Lf %s" : "%.3Lg %s", bytes, units[u]);
  return buf;
}

Handle attribute_type(hid_t a) { return opened(H5Aget_type(a), H5Tclose, "H5Aget_type failed"); }
Handle attribute_space(hid_t a) { return opened(H5Aget_space(a), H5Sclose, "H5Aget_space failed"); }

hssize_t point_count(const Handle& space) {
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0)
    malformed(
        "H5Sget_simple_extent_npoints returns negative value for the number of elements in the dataspace");
  return n;
}

/// The one string of an attribute or dataset whose (string) datatype is `type`, variable- or
/// fixed-length (up to its first NUL, as before). `read(buffer)` is H5Aread or H5Dread of it
/// in `type`; `vlen_failure` and `fixed_failure` name a failed read; `check_size(bytes)` is
/// called with a fixed length before it is allocated.
template <class Read, class CheckSize>
std::string read_string(const Handle& type, const Read& read, const char* vlen_failure,
                        const char* fixed_failure, const CheckSize& check_size) {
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
  check_size(size);
  std::vector<char> buf(size + 1, '\0');
  if (read(static_cast<void*>(buf.data())) < 0) malformed(fixed_failure);
  return std::string(buf.data());
}

}  // namespace

void malformed(const char* detail) { throw Malformed{detail}; }

Handle opened(hid_t id, Handle::Close close, const char* detail) {
  return Handle::checked(id, close, [&] { malformed(detail); });
}

Handle dataset_type(hid_t ds) { return opened(H5Dget_type(ds), H5Tclose, "H5Dget_type failed"); }
Handle dataset_space(hid_t ds) { return opened(H5Dget_space(ds), H5Sclose, "H5Dget_space failed"); }

H5T_class_t type_class(const Handle& type) {
  const H5T_class_t c = H5Tget_class(type.get());
  if (c == H5T_NO_CLASS) malformed("H5Tget_class returns H5T_NO_CLASS");
  return c;
}

bool is_numeric(H5T_class_t c) { return c == H5T_INTEGER || c == H5T_FLOAT; }

void Reader::fail(const std::string& what) const { throw Error(path_ + ": " + what); }

bool Reader::exists(const std::string& object_path) const {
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

Handle Reader::group(const std::string& p) const {
  if (!exists(p)) fail("missing group '" + p + "'");
  return Handle::checked(H5Gopen2(file_, p.c_str(), H5P_DEFAULT), H5Gclose,
                         [&] { fail("'" + p + "' is not a group"); });
}

Handle Reader::dataset(const std::string& p) const {
  if (!exists(p)) fail("missing dataset '" + p + "'");
  Handle ds = Handle::checked(H5Dopen2(file_, p.c_str(), H5P_DEFAULT), H5Dclose,
                              [&] { fail("'" + p + "' is not a dataset"); });
  require_filters(ds, p);
  return ds;
}

// A dataset compressed with a mandatory filter this HDF5 library lacks would fail to read as if
// the file were damaged: say which filter. An optional one may have been skipped when writing.
void Reader::require_filters(const Handle& ds, const std::string& p) const {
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

bool Reader::has_attribute(const Handle& obj, const std::string& name) {
  const htri_t e = H5Aexists(obj.get(), name.c_str());
  if (e < 0) malformed("H5Aexists failed");
  return e > 0;
}

Handle Reader::attribute(const Handle& obj, const std::string& where, const std::string& name) const {
  if (!has_attribute(obj, name)) fail("missing attribute '" + name + "' on '" + where + "'");
  return opened(H5Aopen(obj.get(), name.c_str(), H5P_DEFAULT), H5Aclose, "H5Aopen failed");
}

std::string Reader::label(const std::string& where, const std::string& name) {
  return "attribute '" + name + "' on '" + where + "'";
}

void Reader::check_declared(const std::string& what, hsize_t elements, std::size_t element_size,
                            std::optional<hsize_t> stored) const {
  const long double declared = static_cast<long double>(elements) * element_size;
  const long double file = static_cast<long double>(file_size_);
  const std::string in_file = "the file holds " + bytes_text(file);
  if (!stored) {  // an attribute: stored as it is
    if (declared > file) fail(what + " declares " + bytes_text(declared) + " of values but " + in_file);
    return;
  }
  const long double have = static_cast<long double>(*stored);
  if (have > file) fail(what + " claims " + bytes_text(have) + " of storage but " + in_file);
  if (declared > static_cast<long double>(kMaxInflation) * have)
    fail(what + " declares " + std::to_string(elements) + " values (" + bytes_text(declared) + ") from " +
         bytes_text(have) + " stored in the file: more than any compression gives (" +
         std::to_string(kMaxInflation) + ":1); the file is damaged or was not written as a map");
  const long double total = static_cast<long double>(declared_) + declared;
  if (total > static_cast<long double>(kMaxInflation) * file)
    fail(what + " brings the datasets' declared values to " + bytes_text(total) + ", more than " +
         std::to_string(kMaxInflation) + " times the file's " + bytes_text(file) +
         "; the file is damaged or was not written as a map");
  declared_ = static_cast<std::uint64_t>(total);
}

std::string Reader::get_string(const Handle& obj, const std::string& where, const std::string& name) const {
  const Handle a = attribute(obj, where, name);
  const Handle type = attribute_type(a.get());
  if (type_class(type) != H5T_STRING) fail(label(where, name) + " is not a string");
  if (point_count(attribute_space(a.get())) != 1) fail(label(where, name) + " is not a single string");
  return read_string(
      type, [&](void* buf) { return H5Aread(a.get(), type.get(), buf); }, "H5Aread failed", "H5Aread failed",
      [&](std::size_t size) { check_declared(label(where, name), 1, size, std::nullopt); });
}

Handle Reader::numeric_attribute(const Handle& obj, const std::string& where, const std::string& name,
                                 hssize_t count) const {
  Handle a = attribute(obj, where, name);
  if (!is_numeric(type_class(attribute_type(a.get())))) fail(label(where, name) + " is not numeric");
  const hssize_t have = point_count(attribute_space(a.get()));
  if (have != count)
    fail(label(where, name) + " must have " + std::to_string(count) + " value(s), has " +
         std::to_string(have));
  return a;
}

std::vector<std::string> Reader::get_strings(const Handle& obj, const std::string& where,
                                             const std::string& name) const {
  const Handle a = attribute(obj, where, name);
  const Handle ft = attribute_type(a.get());
  if (type_class(ft) != H5T_STRING) fail(label(where, name) + " is not a string array");
  const Handle space = attribute_space(a.get());
  const hssize_t n = point_count(space);
  std::vector<std::string> out;
  if (n <= 0) return out;
  check_declared(label(where, name), hsize_t(n), std::max<std::size_t>(1, H5Tget_size(ft.get())),
                 std::nullopt);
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

hsize_t Reader::array_shape(const Handle& ds, const std::string& p, int rank, hssize_t rows, hssize_t cols,
                            hsize_t* dims) const {
  const Handle type = dataset_type(ds.get());
  if (!is_numeric(type_class(type))) fail("dataset '" + p + "' is not numeric");
  const Handle space = dataset_space(ds.get());
  const int have = H5Sget_simple_extent_ndims(space.get());
  if (have < 0)
    malformed("H5Sget_simple_extent_ndims returns negative value for dimensionality of the dataspace");
  if (have != rank)
    fail("dataset '" + p + "' must have " + std::to_string(rank) + " dimension(s), has " +
         std::to_string(have));
  if (H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0)
    malformed("H5Sget_simple_extent_dims returns negative number of dimensions");
  if (rows >= 0 && dims[0] != hsize_t(rows))
    fail("dataset '" + p + "' has " + std::to_string(dims[0]) + " rows, expected " + std::to_string(rows));
  if (rank == 2 && cols >= 0 && dims[1] != hsize_t(cols))
    fail("dataset '" + p + "' has " + std::to_string(dims[1]) + " columns, expected " + std::to_string(cols));
  const hsize_t columns = rank == 2 ? dims[1] : 1;
  hsize_t total = 0;
  if (__builtin_mul_overflow(dims[0], columns, &total))
    fail("dataset '" + p + "' declares " + std::to_string(dims[0]) + " x " + std::to_string(columns) +
         " values, past 64-bit sizes");
  const std::size_t element = std::max<std::size_t>(1, H5Tget_size(type.get()));
  check_declared("dataset '" + p + "'", total, element, H5Dget_storage_size(ds.get()));
  return total;
}

std::string Reader::get_string_dataset(const std::string& p) const {
  const Handle ds = dataset(p);
  const Handle type = dataset_type(ds.get());
  if (type_class(type) != H5T_STRING || point_count(dataset_space(ds.get())) != 1)
    fail("dataset '" + p + "' is not a single string");
  return read_string(
      type, [&](void* buf) { return H5Dread(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf); },
      "H5Dread failed for variable length string", "H5Dread failed for fixed length string",
      [&](std::size_t size) {
        check_declared("dataset '" + p + "'", 1, size, H5Dget_storage_size(ds.get()));
      });
}

std::map<std::string, double> Reader::get_all_numbers(const Handle& g, const std::string& where) const {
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

}  // namespace graspmap::map_hdf5
