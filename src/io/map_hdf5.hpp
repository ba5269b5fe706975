#pragma once
// Shared by map_write.cpp and map_read.cpp (both on the HDF5 C API): the HDF5 layout's identity,
// the lock every HDF5 call holds (HDF5 in this build is not thread-safe) and an identifier closed
// on scope exit. Layout: docs/map-format.md.
#include <hdf5.h>

#include <mutex>

#include "graspmap/map_io.hpp"

namespace graspmap::map_hdf5 {

constexpr const char* kFormat = "graspmap-map";
constexpr int kFormatVersion = kMapFormatVersion;

inline std::mutex& hdf5_mutex() {
  static std::mutex m;
  return m;
}

/// Holds hdf5_mutex() for its lifetime and keeps HDF5 from printing its error stack to stderr
/// (for good: the map code reports every failure itself, as a graspmap::Error).
class Lock {
 public:
  Lock() : lock_(hdf5_mutex()) { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

 private:
  std::lock_guard<std::mutex> lock_;
};

/// An HDF5 identifier closed on scope exit (a failed close there is ignored). Invalid (get() < 0)
/// when the call that returned the identifier failed; nothing is closed then.
class Handle {
 public:
  using Close = herr_t (*)(hid_t);
  Handle(hid_t id, Close close) noexcept : id_(id), close_(close) {}
  /// `id` as a Handle; calls fail() (which throws) when the call that returned `id` failed.
  template <class Fail>
  static Handle checked(hid_t id, Close close, const Fail& fail) {
    Handle h(id, close);
    if (!h.valid()) fail();
    return h;
  }
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle& operator=(Handle&&) = delete;

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Closes now and returns the close's status (negative on failure; 0 when already invalid).
  herr_t close() {
    const hid_t id = id_;
    id_ = -1;
    return id >= 0 ? close_(id) : 0;
  }

 private:
  hid_t id_;
  Close close_;
};

}  // namespace graspmap::map_hdf5
