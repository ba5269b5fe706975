#pragma once
// Shared by map_write.cpp and map_read.cpp: the HDF5 layout's identity and the lock every HDF5
// call holds (HDF5 in this build is not thread-safe). Layout: docs/map-format.md.
#include <mutex>

namespace graspmap::map_hdf5 {

constexpr const char* kFormat = "graspmap-map";
constexpr int kFormatVersion = 1;

inline std::mutex& hdf5_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace graspmap::map_hdf5
