#pragma once
// Callbacks of the long-running stages (normal estimation, map building): progress with
// cancellation, and warnings about the input that do not stop the work.
#include <cstdint>
#include <functional>
#include <string>

namespace graspmap {

/// Called now and then with (work done, total work); from any thread, never concurrently.
/// Return false to cancel: the work stops at the next block and graspmap::Cancelled is thrown.
using ProgressFn = std::function<bool(std::int64_t done, std::int64_t total)>;

/// Receives a warning as soon as it arises: one line that names the source and the problem (the
/// same lines ObjectModel::warnings() keeps).
using WarningFn = std::function<void(const std::string& message)>;

}  // namespace graspmap
