// The CLI's progress display (apps/progress_bar): the text of a line (stage, percentage, rate with
// its unit, ETA) and when lines and bars are printed, driven by a fake clock (no sleeping).
#include <gtest/gtest.h>

#include <sstream>

#include "progress_bar.hpp"

namespace graspmap::cli {
namespace {

TEST(ProgressText, StagePercentageRateAndEta) {
  EXPECT_EQ(progress_text(ProgressStage::Normals, 450000, 1000000, 1.2),
            "normals: 45.0% (450k of 1.00M points) in 1.2 s, 375k points/s, ETA 1.5 s");
  EXPECT_EQ(progress_text(ProgressStage::Reading, 6000000, 12000000, 0.5),
            "reading: 50.0% (6.0 of 12.0 MB) in 0.5 s, 12.0 MB/s, ETA 0.5 s");
  EXPECT_EQ(progress_text(ProgressStage::Evaluation, 1234, 98765, 2.0),
            "evaluation: 1.2% (1234 of 98.8k cells) in 2.0 s, 617 cells/s, ETA 2 min 38 s");
  EXPECT_EQ(progress_text(ProgressStage::PhysicsTrials, 7, 20, 3.5),
            "physics trials: 35.0% (7 of 20 trials) in 3.5 s, 2 trials/s, ETA 6.5 s");
}

TEST(ProgressText, NoRateYetAndFinishedStages) {
  EXPECT_EQ(progress_text(ProgressStage::Candidates, 0, 88, 0.6),
            "candidates: 0.0% (0 of 88 orientations) in 0.6 s, 0 orientations/s, ETA ?");
  EXPECT_EQ(progress_text(ProgressStage::Writing, 3000000, 3000000, 1.5),
            "writing: 100.0% (3.0 of 3.0 MB) in 1.5 s, 2.0 MB/s, done");
  EXPECT_EQ(progress_text(ProgressStage::Clustering, 0, 0, 0.0),
            "clustering: 100.0% (0 of 0 points) in 0.0 s, 0 points/s, done");
}

TEST(ProgressText, EtaInSecondsMinutesAndHours) {
  EXPECT_EQ(eta_text(3.21), "ETA 3.2 s");
  EXPECT_EQ(eta_text(59.9), "ETA 59.9 s");
  EXPECT_EQ(eta_text(125), "ETA 2 min 05 s");
  EXPECT_EQ(eta_text(3720), "ETA 1 h 02 min");
  EXPECT_EQ(eta_text(-1), "ETA ?");
  EXPECT_EQ(eta_text(1.0 / 0.0), "ETA ?");
}

TEST(ProgressText, BarForATerminal) {
  EXPECT_EQ(progress_bar_text(ProgressStage::Evaluation, 50, 100, 2.0, 10),
            "evaluation [#####     ] 50.0% (50 of 100 cells) in 2.0 s, 25 cells/s, ETA 2.0 s");
  EXPECT_EQ(progress_bar_text(ProgressStage::Segmentation, 500, 500, 1.0, 4),
            "segmentation [####] 100.0% (500 of 500 iterations) in 1.0 s, 500 iterations/s, done");
}

/// A ProgressBar on a string with a clock the test sets.
struct FakeTerminal {
  explicit FakeTerminal(bool tty, bool enabled = true)
      : bar(ProgressBarOptions{.enabled = enabled,
                               .tty = tty,
                               .first_show = 0.5,
                               .line_interval = 2.0,
                               .redraw_interval = 0.1,
                               .clock = [this] { return now; },
                               .out = &out}) {}
  /// Reports at time t and returns what was printed since the last call.
  std::string at(double t, ProgressStage stage, std::int64_t done, std::int64_t total) {
    now = t;
    EXPECT_TRUE(bar.update(stage, done, total));
    std::string printed = out.str().substr(seen);
    seen = out.str().size();
    return printed;
  }
  double now = 0;
  std::ostringstream out;
  std::size_t seen = 0;
  ProgressBar bar;
};

TEST(ProgressBarLines, FirstLineAfterHalfASecondThenEveryIntervalThenTheEnd) {
  FakeTerminal t(false);
  const auto N = ProgressStage::Normals;
  EXPECT_EQ(t.at(10.0, N, 0, 1000), "");
  EXPECT_EQ(t.at(10.3, N, 100, 1000), "");  // too early
  EXPECT_EQ(t.at(10.6, N, 300, 1000),
            "normals: 30.0% (300 of 1000 points) in 0.6 s, 500 points/s, ETA 1.4 s\n");
  EXPECT_EQ(t.at(11.0, N, 400, 1000), "");  // within the line interval
  EXPECT_EQ(t.at(12.7, N, 900, 1000),
            "normals: 90.0% (900 of 1000 points) in 2.7 s, 333 points/s, ETA 0.3 s\n");
  EXPECT_EQ(t.at(13.0, N, 1000, 1000),
            "normals: 100.0% (1000 of 1000 points) in 3.0 s, 333 points/s, done\n");
  // The next stage has its own lines, timed from its own start; a quick one prints nothing.
  const auto C = ProgressStage::Candidates;
  EXPECT_EQ(t.at(13.0, C, 0, 88), "");
  EXPECT_EQ(t.at(13.4, C, 88, 88), "");
  const auto E = ProgressStage::Evaluation;
  EXPECT_EQ(t.at(13.4, E, 0, 500), "");
  EXPECT_EQ(t.at(14.4, E, 100, 500),
            "evaluation: 20.0% (100 of 500 cells) in 1.0 s, 100 cells/s, ETA 4.0 s\n");
  t.bar.finish();  // cancelled or failed: no final line, nothing more
  EXPECT_EQ(t.at(14.5, ProgressStage::Writing, 0, 10), "");
}

TEST(ProgressBarLines, TheSameStageAgainStartsAfresh) {
  FakeTerminal t(false);
  const auto R = ProgressStage::Reading;
  EXPECT_EQ(t.at(0.0, R, 0, 1000000), "");
  EXPECT_EQ(t.at(0.2, R, 1000000, 1000000), "");
  EXPECT_EQ(t.at(0.2, R, 0, 2000000), "");  // a second file: its own clock
  EXPECT_EQ(t.at(0.6, R, 500000, 2000000), "");
  EXPECT_EQ(t.at(0.8, R, 1200000, 2000000), "reading: 60.0% (1.2 of 2.0 MB) in 0.6 s, 2.0 MB/s, ETA 0.4 s\n");
}

TEST(ProgressBarTerminal, ABarRedrawnInPlaceEndedByANewline) {
  FakeTerminal t(true);
  const auto E = ProgressStage::Evaluation;
  EXPECT_EQ(t.at(0.0, E, 0, 100), "");
  const std::string first = t.at(0.5, E, 10, 100);
  EXPECT_EQ(first.front(), '\r');
  EXPECT_NE(first.find("evaluation ["), std::string::npos);
  EXPECT_NE(first.find("ETA 4.5 s"), std::string::npos);
  EXPECT_EQ(first.find('\n'), std::string::npos);
  EXPECT_EQ(t.at(0.55, E, 12, 100), "");  // within the redraw interval
  EXPECT_NE(t.at(0.7, E, 20, 100).find("ETA 2.8 s"), std::string::npos);
  const std::string last = t.at(1.0, E, 100, 100);
  EXPECT_EQ(last.front(), '\r');
  EXPECT_NE(last.find("done"), std::string::npos);
  EXPECT_EQ(last.back(), '\n');
  // A bar left unfinished (an error) gets its newline from finish().
  EXPECT_EQ(t.at(1.0, ProgressStage::Writing, 0, 100), "");
  EXPECT_NE(t.at(2.0, ProgressStage::Writing, 50, 100).find("writing ["), std::string::npos);
  t.bar.finish();
  EXPECT_EQ(t.out.str().substr(t.seen), "\n");
}

TEST(ProgressBarQuiet, PrintsNothing) {
  FakeTerminal t(false, false);
  EXPECT_EQ(t.at(0.0, ProgressStage::Normals, 0, 10), "");
  EXPECT_EQ(t.at(5.0, ProgressStage::Normals, 5, 10), "");
  EXPECT_EQ(t.at(9.0, ProgressStage::Normals, 10, 10), "");
}

}  // namespace
}  // namespace graspmap::cli
