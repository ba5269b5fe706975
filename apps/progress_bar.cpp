#include "progress_bar.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>

namespace graspmap::cli {

namespace {

bool in_bytes(ProgressStage stage) { return progress_unit(stage) == "bytes"; }

/// A count with three significant digits: 999, 12.3k, 450k, 1.00M, 25.0M, 3.10G.
std::string amount(double v) {
  if (v < 1e4) return fmt::format("{:.0f}", v);
  const auto scaled = [](double x, const char* suffix) {
    return fmt::format("{:.{}f}{}", x, x < 10 ? 2 : x < 100 ? 1 : 0, suffix);
  };
  if (v < 1e6) return scaled(v / 1e3, "k");
  if (v < 1e9) return scaled(v / 1e6, "M");
  return scaled(v / 1e9, "G");
}

std::string fields(ProgressStage stage, std::int64_t done, std::int64_t total, double elapsed) {
  const double fraction = total > 0 ? std::clamp(double(done) / double(total), 0.0, 1.0) : 1.0;
  const double rate = elapsed > 0 ? double(done) / elapsed : 0;
  std::string out = fmt::format("{:.1f}% (", 100 * fraction);
  if (in_bytes(stage))
    out += fmt::format("{:.1f} of {:.1f} MB) in {:.1f} s, {:.1f} MB/s", double(done) / 1e6,
                       double(total) / 1e6, elapsed, rate / 1e6);
  else
    out += fmt::format("{} of {} {}) in {:.1f} s, {} {}/s", amount(double(done)), amount(double(total)),
                       progress_unit(stage), elapsed, amount(rate), progress_unit(stage));
  if (done >= total) return out + ", done";
  return out + ", " + eta_text(rate > 0 ? double(total - done) / rate : -1);
}

}  // namespace

std::string eta_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "ETA ?";
  if (seconds < 59.95) return fmt::format("ETA {:.1f} s", seconds);
  const long long s = std::llround(seconds);
  if (s < 3600) return fmt::format("ETA {} min {:02d} s", s / 60, s % 60);
  return fmt::format("ETA {} h {:02d} min", s / 3600, (s % 3600) / 60);
}

std::string progress_text(ProgressStage stage, std::int64_t done, std::int64_t total, double elapsed) {
  return fmt::format("{}: {}", progress_stage_name(stage), fields(stage, done, total, elapsed));
}

std::string progress_bar_text(ProgressStage stage, std::int64_t done, std::int64_t total, double elapsed,
                              int width) {
  const double fraction = total > 0 ? std::clamp(double(done) / double(total), 0.0, 1.0) : 1.0;
  const int filled = int(fraction * width);
  return fmt::format("{} [{}{}] {}", progress_stage_name(stage), std::string(std::size_t(filled), '#'),
                     std::string(std::size_t(width - filled), ' '), fields(stage, done, total, elapsed));
}

ProgressBar::ProgressBar(ProgressBarOptions options)
    : options_(std::move(options)), out_(options_.out ? options_.out : &std::cerr) {
  if (!options_.clock)
    options_.clock = [] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    };
  if (options_.enabled && options_.ticker) ticker_ = std::thread([this] { tick(); });
}

void ProgressBar::tick() {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto period = std::chrono::duration<double>(std::min(options_.redraw_interval, 0.1));
  while (!wake_.wait_for(lock, period, [this] { return stop_; }))
    if (active_) {
      now_ = options_.clock();
      show_if_due();
    }
}

namespace {
ProgressBarOptions terminal_options(bool enabled) {
  ProgressBarOptions o;
  o.enabled = enabled;
  o.tty = isatty(STDERR_FILENO) != 0;
  o.ticker = true;
  // GRASPMAP_PROGRESS_INTERVAL=S: first show after S seconds and a line every S seconds (tests
  // use 0: every report is printed).
  if (const char* v = std::getenv("GRASPMAP_PROGRESS_INTERVAL")) {
    char* end = nullptr;
    const double s = std::strtod(v, &end);
    if (end != v && *end == '\0' && std::isfinite(s) && s >= 0) o.first_show = o.line_interval = s;
  }
  return o;
}
}  // namespace

ProgressBar::ProgressBar(bool enabled) : ProgressBar(terminal_options(enabled)) {}

ProgressBar::~ProgressBar() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (ticker_.joinable()) ticker_.join();
  finish();
}

ProgressFn ProgressBar::callback() {
  return [this](ProgressStage stage, std::int64_t done, std::int64_t total) {
    return update(stage, done, total);
  };
}

bool ProgressBar::update(ProgressStage stage, std::int64_t done, std::int64_t total) {
  if (!options_.enabled) return true;
  std::lock_guard<std::mutex> lock(mutex_);
  now_ = options_.clock();
  if (!active_ || stage != stage_) {
    finish_locked();
    active_ = true;
    stage_ = stage;
    start_ = last_print_ = now_;
  }
  done_ = done;
  total_ = total;
  if (done >= total) {  // the stage is complete: its last line, if it was shown
    if (shown_) print(true);
    finish_locked();
  } else {
    show_if_due();
  }
  return true;
}

void ProgressBar::show_if_due() {
  if (!shown_) {
    if (now_ - start_ >= options_.first_show) print(false);
  } else if (now_ - last_print_ >= (options_.tty ? options_.redraw_interval : options_.line_interval)) {
    print(false);
  }
}

void ProgressBar::print(bool final) {
  shown_ = true;
  last_print_ = now_;
  const double elapsed = now_ - start_;
  if (!options_.tty) {
    *out_ << progress_text(stage_, done_, total_, elapsed) << '\n' << std::flush;
    return;
  }
  std::string text = progress_bar_text(stage_, done_, total_, elapsed);
  const std::size_t length = text.size();
  if (length < drawn_) text.append(drawn_ - length, ' ');
  drawn_ = length;
  *out_ << '\r' << text << (final ? "\n" : "") << std::flush;
  if (final) drawn_ = 0;
}

void ProgressBar::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  finish_locked();
}

void ProgressBar::finish_locked() {
  if (active_ && shown_ && options_.tty && drawn_ > 0) *out_ << '\n' << std::flush;
  active_ = shown_ = false;
  drawn_ = 0;
}

}  // namespace graspmap::cli
