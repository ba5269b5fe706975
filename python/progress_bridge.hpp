#pragma once
// The C++ ProgressFn that long library calls (build_map, Planner::plan) get from Python: it calls
// the Python callback with the GIL and lets Ctrl-C cancel the call.
#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include "common.hpp"
#include "graspmap/progress.hpp"

namespace graspmap::python {

using Clock = std::chrono::steady_clock;

/// How often the calling thread checks for Ctrl-C (Python signal handlers) while a map is built.
constexpr auto kSignalCheckInterval = std::chrono::milliseconds(100);

/// The C++ ProgressFn handed to build_map. It runs on TBB worker threads without the GIL and
/// takes the GIL only to call the Python callback, or (on the calling thread, at most every
/// kSignalCheckInterval) to run pending signal handlers so that Ctrl-C cancels the build. An
/// exception from either is kept in `error` and cancels the build (returns false); build_map's
/// graspmap::Cancelled is then replaced by that exception.
class ProgressBridge {
 public:
  explicit ProgressBridge(py::object callback)
      : callback_(std::move(callback)), caller_(std::this_thread::get_id()), last_check_(Clock::now()) {}

  bool operator()(ProgressStage stage, std::int64_t done, std::int64_t total) {
    const bool on_caller = std::this_thread::get_id() == caller_;
    bool check_signals = false;
    if (on_caller && Clock::now() - last_check_ >= kSignalCheckInterval) {
      check_signals = true;
      last_check_ = Clock::now();
    }
    if (callback_.is_none() && !check_signals) return true;
    py::gil_scoped_acquire gil;
    if (error_) return false;
    try {
      if (check_signals && PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (callback_.is_none()) return true;
      const py::object result = callback_(std::string(progress_stage_name(stage)), done, total);
      if (result.is_none()) return true;
      const int keep_going = PyObject_IsTrue(result.ptr());
      if (keep_going < 0) throw py::error_already_set();
      return keep_going != 0;
    } catch (py::error_already_set& e) {
      error_.emplace(std::move(e));
      return false;
    }
  }

  /// The Python exception that cancelled the build, if any (call with the GIL).
  std::optional<py::error_already_set>& error() { return error_; }

 private:
  py::object callback_;
  std::thread::id caller_;
  Clock::time_point last_check_;  // only the calling thread reads or writes it
  std::optional<py::error_already_set> error_;
};

}  // namespace graspmap::python
