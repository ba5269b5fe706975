#pragma once
// Progress on stderr, one stage after another (graspmap::ProgressFn): on a terminal a bar redrawn
// in place, otherwise plain lines every few seconds; each with the stage, the percentage, the rate
// and the ETA. A stage shows only once it has run for a moment, so quick runs print nothing.
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <mutex>
#include <string>
#include <thread>

#include "graspmap/progress.hpp"

namespace graspmap::cli {

/// The text of one progress line for `stage` after `elapsed` seconds in it, e.g.
/// "normals: 45.0% (450k of 1.00M points) in 1.2 s, 375k points/s, ETA 1.5 s"; bytes are shown in
/// MB ("reading: 50.0% (6.0 of 12.0 MB) in 0.5 s, 12.0 MB/s, ETA 0.5 s"); "ETA ?" before any
/// work is done; a finished stage ends with "done" instead of the ETA.
std::string progress_text(ProgressStage stage, std::int64_t done, std::int64_t total, double elapsed);
/// progress_text with a bar of `width` cells after the stage name, for a terminal:
/// "normals [##########              ] 45.0% (450k of 1.00M points) in 1.2 s, ...".
std::string progress_bar_text(ProgressStage stage, std::int64_t done, std::int64_t total, double elapsed,
                              int width = 24);
/// "ETA 3.2 s", "ETA 2 min 05 s", "ETA 1 h 02 min"; "ETA ?" for a negative or non-finite time.
std::string eta_text(double seconds);

struct ProgressBarOptions {
  bool enabled = true;            ///< false: print nothing (-q)
  bool tty = false;               ///< a bar redrawn in place; else plain lines
  double first_show = 0.5;        ///< a stage shows once it has run this long (s)
  double line_interval = 2.0;     ///< seconds between plain lines of a stage
  double redraw_interval = 0.1;   ///< seconds between redraws of the bar
  std::function<double()> clock;  ///< seconds, any origin; empty: std::chrono::steady_clock
  std::ostream* out = nullptr;    ///< nullptr: std::cerr
  /// A thread that redraws every redraw_interval between reports, so that a stage whose first
  /// block is slow still shows after first_show (the CLI's; tests drive the clock instead).
  bool ticker = false;
};

class ProgressBar {
 public:
  explicit ProgressBar(ProgressBarOptions options);
  /// The CLI's: on stderr, a bar when stderr is a terminal; silent unless `enabled`.
  explicit ProgressBar(bool enabled);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// Takes one report. A stage other than the current one, or the current one again after it
  /// reached its total, starts a new bar or line. Returns true (never cancels).
  bool update(ProgressStage stage, std::int64_t done, std::int64_t total);
  /// update() as a graspmap::ProgressFn; the bar must outlive it.
  ProgressFn callback();
  /// Ends the current stage's bar (a newline on a terminal when it was drawn).
  void finish();

 private:
  void print(bool final);
  void show_if_due();  // with mutex_ held
  void finish_locked();
  void tick();

  std::mutex mutex_;  // reports and the ticker
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread ticker_;
  ProgressBarOptions options_;
  std::ostream* out_;
  bool active_ = false, shown_ = false;
  ProgressStage stage_ = ProgressStage::Reading;
  std::int64_t done_ = 0, total_ = 0;
  double start_ = 0, last_print_ = 0, now_ = 0;
  std::size_t drawn_ = 0;  // length of the bar last drawn (to blank a longer one)
};

}  // namespace graspmap::cli
