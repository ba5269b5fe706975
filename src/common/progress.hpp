#pragma once
// Progress of a parallel stage: counts work done, forwards it to the caller's ProgressFn
// (serialised by a mutex) and remembers a cancellation (private to the library).
#include <atomic>
#include <cstdint>
#include <mutex>

#include "graspmap/error.hpp"
#include "graspmap/progress.hpp"

namespace graspmap::detail {

class Progress {
 public:
  /// `what` names the stage in the Cancelled message ("map building").
  Progress(const ProgressFn& fn, std::int64_t total, const char* what)
      : fn_(fn), total_(total), what_(what) {}
  void add(std::int64_t n) {
    if (!fn_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    done_ += n;
    if (!fn_(done_, total_)) cancelled_ = true;
  }
  bool cancelled() const { return cancelled_; }
  /// Throws graspmap::Cancelled when the callback asked to stop.
  void check() const {
    if (cancelled_) throw Cancelled(std::string(what_) + " cancelled");
  }

 private:
  const ProgressFn& fn_;
  std::int64_t total_;
  const char* what_;
  std::int64_t done_ = 0;
  std::mutex mutex_;
  std::atomic<bool> cancelled_{false};
};

}  // namespace graspmap::detail
