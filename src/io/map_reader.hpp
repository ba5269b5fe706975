#pragma once
// The HDF5 side of read_map (map_read.cpp): groups, attributes and datasets by path, with the
// errors that name them, and a bound on what a declared size makes the reader allocate
// (map_reader.cpp, "Sizes"). Layout: docs/map-format.md.
#include <cstdint>
#include <map>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "io/map_hdf5.hpp"

namespace graspmap::map_hdf5 {

/// An HDF5 call failed where a well-formed file gives no failure (a damaged file); read_map
/// reports it as "malformed map: <detail> (the file may be truncated)". The details are the
/// ones the HDF5 C++ API gave for the same calls, which this reader used before.
struct Malformed {
  const char* detail;
};

[[noreturn]] void malformed(const char* detail);

/// `id` as a Handle, or Malformed{detail} when the call that returned it failed.
Handle opened(hid_t id, Handle::Close close, const char* detail);

Handle dataset_type(hid_t ds);
Handle dataset_space(hid_t ds);
H5T_class_t type_class(const Handle& type);
bool is_numeric(H5T_class_t c);

class Reader {
 public:
  /// `file_size`: the file's bytes on disk, which bound every declared size (map_reader.cpp).
  Reader(const std::string& path, hid_t file, std::uint64_t file_size)
      : path_(path), file_(file), file_size_(file_size) {}

  [[noreturn]] void fail(const std::string& what) const;

  bool exists(const std::string& object_path) const;
  Handle group(const std::string& p) const;
  Handle dataset(const std::string& p) const;  ///< refuses filters this HDF5 lacks
  void require_filters(const Handle& dataset, const std::string& p) const;
  static bool has_attribute(const Handle& obj, const std::string& name);
  Handle attribute(const Handle& obj, const std::string& where, const std::string& name) const;
  static std::string label(const std::string& where, const std::string& name);

  std::string get_string(const Handle& obj, const std::string& where, const std::string& name) const;

  /// Numeric attribute with `count` elements (1 for a scalar), converted to T (`mem_type`).
  template <class T>
  std::vector<T> get_numbers(const Handle& obj, const std::string& where, const std::string& name,
                             hid_t mem_type, hssize_t count) const {
    const Handle a = numeric_attribute(obj, where, name, count);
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
                                       const std::string& name) const;

  /// Reads a rank-`rank` numeric dataset; checks rows (when >= 0) and columns (when >= 0), and
  /// its declared size against the file's (check_declared) before allocating.
  template <class T>
  std::vector<T> get_array(const std::string& p, hid_t mem_type, int rank, hssize_t rows, hssize_t cols,
                           hsize_t* out_dims = nullptr) const {
    const Handle ds = dataset(p);
    hsize_t dims[2] = {0, 0};
    const hsize_t total = array_shape(ds, p, rank, rows, cols, dims);
    if (out_dims) {
      out_dims[0] = dims[0];
      out_dims[1] = rank == 2 ? dims[1] : 1;
    }
    std::vector<T> v;
    try {
      v.resize(total);
    } catch (const std::bad_alloc&) {
      fail("dataset '" + p + "': cannot allocate " + std::to_string(total) + " values");
    }
    if (total > 0 && H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
      malformed("H5Dread failed");
    return v;
  }

  /// The single string of a dataset.
  std::string get_string_dataset(const std::string& p) const;

  /// Every (numeric) attribute of a group, by name.
  std::map<std::string, double> get_all_numbers(const Handle& g, const std::string& where) const;

 private:
  Handle numeric_attribute(const Handle& obj, const std::string& where, const std::string& name,
                           hssize_t count) const;
  /// Checks a numeric dataset's rank, rows and columns and its declared size; returns its
  /// element count (dims[0] * dims[1]).
  hsize_t array_shape(const Handle& ds, const std::string& p, int rank, hssize_t rows, hssize_t cols,
                      hsize_t* dims) const;
  /// Refuses `what`, a dataset holding `stored` bytes in the file (an attribute: nullopt), whose
  /// `elements` of `element_size` bytes cannot come from them (map_reader.cpp, "Sizes").
  void check_declared(const std::string& what, hsize_t elements, std::size_t element_size,
                      std::optional<hsize_t> stored) const;

  const std::string& path_;
  hid_t file_;
  std::uint64_t file_size_;
  mutable std::uint64_t declared_ = 0;  ///< declared bytes of every dataset read so far
};

}  // namespace graspmap::map_hdf5
