#include "progress_bar.hpp"

#include <unistd.h>

#include <cstdio>

namespace graspmap::cli {

using Clock = std::chrono::steady_clock;

ProgressBar::ProgressBar(std::string label, bool enabled)
    : label_(std::move(label)),
      enabled_(enabled),
      tty_(isatty(STDERR_FILENO) != 0),
      start_(Clock::now()),
      last_(start_) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(std::int64_t done, std::int64_t total) {
  if (!enabled_) return;
  const auto now = Clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < 1.0) return;
  const double since_last = std::chrono::duration<double>(now - last_).count();
  if (shown_ && since_last < (tty_ ? 0.1 : 5.0) && done < total) return;
  last_ = now;
  shown_ = true;
  const double fraction = total > 0 ? double(done) / double(total) : 1.0;
  if (tty_) {
    const int width = 30, filled = int(fraction * width);
    std::fprintf(stderr, "\r%s [%.*s%*s] %5.1f%%  %.1f s", label_.c_str(), filled,
                 "##############################", width - filled, "", 100 * fraction, elapsed);
  } else {
    std::fprintf(stderr, "%s: %.0f%% (%lld/%lld) after %.1f s\n", label_.c_str(), 100 * fraction,
                 static_cast<long long>(done), static_cast<long long>(total), elapsed);
  }
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (enabled_ && shown_ && tty_) std::fputc('\n', stderr);
  shown_ = false;
  enabled_ = false;
}

}  // namespace graspmap::cli
