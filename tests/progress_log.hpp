#pragma once
// Records the reports of a graspmap::ProgressFn and checks the promises of progress.hpp: per
// stage, a first report of 0, a non-decreasing done under a constant total, a last report at the
// total; stages one after another.
#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "graspmap/progress.hpp"

namespace graspmap::test {

struct ProgressReport {
  ProgressStage stage;
  std::int64_t done, total;
};

class ProgressLog {
 public:
  /// Returns false (cancels) at the first report for which `stop` is true.
  explicit ProgressLog(std::function<bool(const ProgressReport&)> stop = {}) : stop_(std::move(stop)) {}

  ProgressFn fn() {
    return [this](ProgressStage stage, std::int64_t done, std::int64_t total) {
      reports.push_back({stage, done, total});
      return !(stop_ && stop_(reports.back()));
    };
  }

  /// The stages in the order they began (a stage that begins again is listed again).
  std::vector<ProgressStage> stages() const {
    std::vector<ProgressStage> out;
    for (std::size_t i = 0; i < reports.size(); ++i)
      if (i == 0 || reports[i].stage != reports[i - 1].stage || reports[i].done < reports[i - 1].done)
        out.push_back(reports[i].stage);
    return out;
  }
  /// Reports of `stage` with 0 < done < total.
  std::size_t intermediate(ProgressStage stage) const {
    std::size_t n = 0;
    for (const ProgressReport& r : reports) n += r.stage == stage && r.done > 0 && r.done < r.total;
    return n;
  }

  /// The promises of progress.hpp, for a run that was not cancelled.
  ::testing::AssertionResult complete() const {
    for (std::size_t i = 0; i < reports.size(); ++i) {
      const ProgressReport& r = reports[i];
      const bool begins = i == 0 || reports[i - 1].done == reports[i - 1].total;
      const std::string at = "report " + std::to_string(i) + " (" +
                             std::string(progress_stage_name(r.stage)) + " " + std::to_string(r.done) + "/" +
                             std::to_string(r.total) + ")";
      if (r.done < 0 || r.done > r.total) return ::testing::AssertionFailure() << at << ": out of range";
      if (begins && r.done != 0) return ::testing::AssertionFailure() << at << ": a stage must begin at 0";
      if (!begins) {
        const ProgressReport& p = reports[i - 1];
        if (p.stage != r.stage)
          return ::testing::AssertionFailure() << at << ": the stage before did not end";
        if (p.total != r.total) return ::testing::AssertionFailure() << at << ": the total changed";
        if (r.done < p.done) return ::testing::AssertionFailure() << at << ": done went down";
      }
    }
    if (!reports.empty() && reports.back().done != reports.back().total)
      return ::testing::AssertionFailure() << "the last stage did not end at its total";
    return ::testing::AssertionSuccess();
  }

  std::vector<ProgressReport> reports;

 private:
  std::function<bool(const ProgressReport&)> stop_;
};

/// Stops at the first report of `stage` with done > 0 (or at its first report when `at_start`).
inline std::function<bool(const ProgressReport&)> stop_in(ProgressStage stage, bool at_start = false) {
  return [=](const ProgressReport& r) { return r.stage == stage && (at_start || r.done > 0); };
}

}  // namespace graspmap::test
