#pragma once
// Progress on stderr: a bar on a terminal, plain periodic lines otherwise; silent for the first
// second so that quick runs print nothing.
#include <chrono>
#include <cstdint>
#include <string>

namespace graspmap::cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label, bool enabled);
  ~ProgressBar();
  void update(std::int64_t done, std::int64_t total);
  void finish();

 private:
  std::string label_;
  bool enabled_, tty_, shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace graspmap::cli
