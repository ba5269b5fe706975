#pragma once
// Progress of one stage: counts work done, forwards it to the caller's ProgressFn (serialised by
// a mutex) and remembers a cancellation (private to the library).
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

#include "graspmap/error.hpp"
#include "graspmap/progress.hpp"

namespace graspmap::detail {

class Progress {
 public:
  /// Reports (stage, 0, total) and throws graspmap::Cancelled when the callback refuses it.
  Progress(const ProgressFn& fn, ProgressStage stage, std::int64_t total)
      : fn_(fn), stage_(stage), total_(std::max<std::int64_t>(total, 0)) {
    if (fn_ && !fn_(stage_, 0, total_)) cancelled_ = true;
    check();
  }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Adds `n` units of work done (thread-safe; call once per block, not per item).
  void add(std::int64_t n) {
    if (!fn_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    report(done_ + n);
  }
  /// Sets the work done so far (serial work: a reader's position); lower values are ignored.
  void set(std::int64_t done) {
    if (!fn_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (done > done_) report(done);
  }
  /// set(done), then check(): the report of serial work, which stops where it is cancelled.
  void advance_to(std::int64_t done) {
    set(done);
    check();
  }
  bool cancelled() const { return cancelled_; }
  /// Throws graspmap::Cancelled ("<stage> cancelled") when the callback asked to stop.
  void check() const {
    if (cancelled_) throw Cancelled(std::string(progress_stage_name(stage_)) + " cancelled");
  }
  /// Reports the total (when not reported yet: the work was smaller than announced), then check().
  void finish() {
    set(total_);
    check();
  }

 private:
  void report(std::int64_t done) {
    done_ = std::min(done, total_);
    if (!cancelled_ && !fn_(stage_, done_, total_)) cancelled_ = true;
  }

  const ProgressFn& fn_;
  ProgressStage stage_;
  std::int64_t total_;
  std::int64_t done_ = 0;
  std::mutex mutex_;
  std::atomic<bool> cancelled_{false};
};

}  // namespace graspmap::detail
