// graspmap validate: trial selection, the parallel runner, ROC/AUC statistics and output files,
// tested with fake trials (no physics). The command line with the real MuJoCo trial is in
// validation_cli_test.cpp.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "analytic_shapes.hpp"
#include "cli_runner.hpp"
#include "graspmap/map.hpp"
#include "graspmap/queries.hpp"
#include "graspmap/validation.hpp"
#include "test_util.hpp"
#include "validation_report.hpp"

namespace graspmap {
namespace {

using test::slurp;

using test::kNaN;

// A map whose cell i has grade grades[i], cell ids 3, 10, 17, ... (not contiguous), distinct
// poses and measures derived from the grade.
GraspMap make_map(const std::vector<double>& grades) {
  GraspMap map;
  map.grid.orientation_count = 7;
  for (std::size_t i = 0; i < grades.size(); ++i) {
    MapCell c;
    c.cell_id = std::int64_t(7 * i + 3);
    c.position = Eigen::Vector3d(0.001 * double(i), -0.002 * double(i % 5), 0.05);
    c.rotation =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.01 * double(i), Eigen::Vector3d(1, 2, 3).normalized()));
    c.measures.fill(kNaN);
    c.measures[kGrade] = grades[i];
    c.measures[kAlignmentMin] = grades[i];
    c.measures[kAlignmentMean] = 0.5;  // constant: AUC 0.5
    c.measures[kCentroidDistance] = 1.0 - grades[i];
    map.cells.push_back(c);
  }
  map.counts.cells_graspable = std::int64_t(map.cells.size());
  return map;
}

// Deciles 0..9 get these many cells; the grade within a decile varies with the index.
GraspMap decile_map(const std::array<int, 10>& per_decile) {
  std::vector<double> grades;
  for (int d = 0; d < 10; ++d)
    for (int k = 0; k < per_decile[std::size_t(d)]; ++k)
      grades.push_back(0.1 * d + 0.099 * (k + 0.5) / per_decile[std::size_t(d)]);
  // interleave so that cell ids are not ordered by grade
  std::vector<double> shuffled;
  for (std::size_t s = 0; s < 7; ++s)
    for (std::size_t i = s; i < grades.size(); i += 7) shuffled.push_back(grades[i]);
  return make_map(shuffled);
}

std::array<int, 10> count_deciles(const std::vector<SelectedCell>& cells, TrialSource source) {
  std::array<int, 10> n{};
  for (const SelectedCell& c : cells)
    if (c.source == source) ++n[std::size_t(c.decile)];
  return n;
}

std::vector<std::int64_t> ids(const std::vector<SelectedCell>& cells) {
  std::vector<std::int64_t> out;
  for (const SelectedCell& c : cells) out.push_back(c.cell->cell_id);
  return out;
}

TEST(ValidationSelection, GradeDeciles) {
  EXPECT_EQ(grade_decile(0.0), 0);
  EXPECT_EQ(grade_decile(0.0999), 0);
  EXPECT_EQ(grade_decile(0.1), 1);
  EXPECT_EQ(grade_decile(0.55), 5);
  EXPECT_EQ(grade_decile(0.9), 9);
  EXPECT_EQ(grade_decile(1.0), 9);
  EXPECT_EQ(grade_decile(1.7), 9);
  EXPECT_EQ(grade_decile(-0.3), 0);
  EXPECT_EQ(grade_decile(kNaN), -1);
}

TEST(ValidationSelection, UniformIndexIsTheRejectionDraw) {
  std::mt19937_64 a(7), b(7);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(uniform_index(a, 1), 0u);
  for (int i = 0; i < 100; ++i) b();
  // a power of two never rejects: the draw is the raw value mod n
  for (int i = 0; i < 100; ++i) EXPECT_EQ(uniform_index(a, 1024), b() % 1024);
  std::array<int, 7> hist{};
  for (int i = 0; i < 7000; ++i) {
    const std::uint64_t v = uniform_index(a, 7);
    ASSERT_LT(v, 7u);
    ++hist[v];
  }
  for (int h : hist) EXPECT_GT(h, 800);  // every value drawn about 1000 times
  EXPECT_THROW(uniform_index(a, 0), Error);
}

TEST(ValidationSelection, StratifiedSharesAndTopK) {
  // Decile 1 has fewer cells than its share, decile 2 none; the top 5 are in decile 9.
  const GraspMap map = decile_map({40, 2, 0, 30, 30, 30, 30, 30, 30, 20});
  TrialSelectionParams p;
  p.stratified = 50;
  p.top_k = 5;
  p.top10_sample = 0;
  const std::vector<SelectedCell> sel = select_trial_cells(map, p);
  ASSERT_EQ(sel.size(), 55u);
  // 9 nonempty deciles: decile 1 gives its 2 cells, the other 8 share 48 = 6 each.
  EXPECT_EQ(count_deciles(sel, TrialSource::Stratified), (std::array<int, 10>{6, 2, 0, 6, 6, 6, 6, 6, 6, 6}));
  EXPECT_EQ(count_deciles(sel, TrialSource::TopK), (std::array<int, 10>{0, 0, 0, 0, 0, 0, 0, 0, 0, 5}));
  // the top-k are exactly best_cells(5)
  std::set<std::int64_t> top;
  for (const MapCell* c : best_cells(map, 5)) top.insert(c->cell_id);
  for (const SelectedCell& c : sel) {
    EXPECT_EQ(c.source == TrialSource::TopK, top.count(c.cell->cell_id) == 1) << c.cell->cell_id;
    EXPECT_EQ(c.decile, grade_decile(c.cell->measures[kGrade]));
  }
  // sorted by cell id, no duplicates
  const std::vector<std::int64_t> v = ids(sel);
  EXPECT_TRUE(std::is_sorted(v.begin(), v.end()));
  EXPECT_EQ(std::set<std::int64_t>(v.begin(), v.end()).size(), v.size());

  // An uneven split: 51 over 8 deciles after decile 1 -> 6 each, the 3 extra to the lowest.
  p.stratified = 53;
  EXPECT_EQ(count_deciles(select_trial_cells(map, p), TrialSource::Stratified),
            (std::array<int, 10>{7, 2, 0, 7, 7, 6, 6, 6, 6, 6}));
  // 100 over {40, 2, 30 x 6, 15}: decile 1 closes, then 98 / 8 = 12 rest 2 (decile 9 can take 12).
  p.stratified = 100;
  EXPECT_EQ(count_deciles(select_trial_cells(map, p), TrialSource::Stratified),
            (std::array<int, 10>{13, 2, 0, 13, 12, 12, 12, 12, 12, 12}));
  // Two deciles close in the same round: 150 / 9 = 16 rest 6 -> deciles 1 (2) and 9 (15 <= 16)
  // close, then 133 / 7 = 19 each.
  p.stratified = 150;
  EXPECT_EQ(count_deciles(select_trial_cells(map, p), TrialSource::Stratified),
            (std::array<int, 10>{19, 2, 0, 19, 19, 19, 19, 19, 19, 15}));
  // More than the map: every cell once.
  p.stratified = 1000;
  const std::vector<SelectedCell> all = select_trial_cells(map, p);
  EXPECT_EQ(all.size(), map.cells.size());
  EXPECT_EQ(count_deciles(all, TrialSource::Stratified),
            (std::array<int, 10>{40, 2, 0, 30, 30, 30, 30, 30, 30, 15}));
}

TEST(ValidationSelection, TopTenPercentSampleIsUniformOverTheRestOfTheTopTenPercent) {
  // 200 cells: the top 10 % are 20 cells; the top 3 are top-k, 5 are drawn from the other 17.
  const GraspMap map = decile_map({20, 20, 20, 20, 20, 20, 20, 20, 20, 20});
  const std::vector<const MapCell*> top = top10_percent_cells(map);
  ASSERT_EQ(top.size(), 20u);
  EXPECT_EQ(top10_percent_cells(GraspMap{}).size(), 0u);
  std::set<std::int64_t> top_ids;
  for (const MapCell* c : top) top_ids.insert(c->cell_id);
  TrialSelectionParams p;
  p.stratified = 30;
  p.top_k = 3;
  p.top10_sample = 5;
  std::map<std::int64_t, int> drawn;  // how often each top-10 % cell is sampled over 2000 seeds
  for (std::uint64_t seed = 1; seed <= 2000; ++seed) {
    p.seed = seed;
    const auto sel = select_trial_cells(map, p);
    ASSERT_EQ(sel.size(), 38u);
    const auto v = ids(sel);
    ASSERT_EQ(std::set<std::int64_t>(v.begin(), v.end()).size(), v.size()) << "no duplicates";
    int n = 0;
    for (const SelectedCell& c : sel) {
      if (c.source != TrialSource::Top10Sample) continue;
      ++n;
      ASSERT_EQ(top_ids.count(c.cell->cell_id), 1u);
      ++drawn[c.cell->cell_id];
    }
    ASSERT_EQ(n, 5);
  }
  // The 3 top-k cells are never sampled; each of the other 17 is drawn with p = 5/17.
  ASSERT_EQ(drawn.size(), 17u);
  for (const MapCell* c : best_cells(map, 3)) EXPECT_EQ(drawn.count(c->cell_id), 0u);
  for (const auto& [id, count] : drawn) EXPECT_NEAR(count / 2000.0, 5.0 / 17, 0.05) << id;
  // Fewer candidates than asked: all of them.
  p.top10_sample = 100;
  int n = 0;
  for (const SelectedCell& c : select_trial_cells(map, p)) n += c.source == TrialSource::Top10Sample;
  EXPECT_EQ(n, 17);
  p.top10_sample = -1;
  EXPECT_GRASPMAP_ERROR(select_trial_cells(map, p), "top10_sample");
}

TEST(ValidationSelection, EveryNonemptyDecileIsCovered) {
  // Very uneven map: 500 cells in decile 0, one in each of 5 and 8.
  const GraspMap map = decile_map({500, 0, 0, 0, 0, 1, 0, 0, 1, 0});
  TrialSelectionParams p;
  p.stratified = 10;
  p.top_k = 0;
  p.top10_sample = 0;
  const auto n = count_deciles(select_trial_cells(map, p), TrialSource::Stratified);
  EXPECT_EQ(n, (std::array<int, 10>{8, 0, 0, 0, 0, 1, 0, 0, 1, 0}));
}

TEST(ValidationSelection, DeterministicForASeedDifferentForAnother) {
  const GraspMap map = decile_map({60, 60, 60, 60, 60, 60, 60, 60, 60, 60});
  TrialSelectionParams p;
  p.stratified = 40;
  p.top_k = 3;
  const auto a = ids(select_trial_cells(map, p));
  const auto b = ids(select_trial_cells(map, p));
  EXPECT_EQ(a, b);
  p.seed = 2;
  const auto c = ids(select_trial_cells(map, p));
  EXPECT_NE(a, c);
  EXPECT_EQ(c.size(), a.size());
  // the top-k do not depend on the seed
  std::set<std::int64_t> sa(a.begin(), a.end()), sc(c.begin(), c.end());
  for (const MapCell* t : best_cells(map, 3)) {
    EXPECT_EQ(sa.count(t->cell_id), 1u);
    EXPECT_EQ(sc.count(t->cell_id), 1u);
  }
}

TEST(ValidationSelection, NanGradesAndBadParameters) {
  GraspMap map = make_map({0.5, kNaN, 0.7, kNaN});
  TrialSelectionParams p;
  p.stratified = 10;
  p.top_k = 4;
  const auto sel = select_trial_cells(map, p);
  ASSERT_EQ(sel.size(), 2u);
  for (const auto& s : sel) EXPECT_FALSE(std::isnan(s.cell->measures[kGrade]));
  p.stratified = -1;
  EXPECT_GRASPMAP_ERROR(select_trial_cells(map, p), "stratified");
  p.stratified = 1;
  p.top_k = -2;
  EXPECT_GRASPMAP_ERROR(select_trial_cells(map, p), "top_k");
}

// ---- ROC / AUC

std::vector<bool> labels(std::initializer_list<int> v) {
  std::vector<bool> out;
  for (int x : v) out.push_back(x != 0);
  return out;
}

double trapezoid(const std::vector<RocPoint>& c) {
  double a = 0;
  for (std::size_t i = 1; i < c.size(); ++i)
    a += (c[i].false_positive_rate - c[i - 1].false_positive_rate) *
         (c[i].true_positive_rate + c[i - 1].true_positive_rate) / 2;
  return a;
}

TEST(ValidationAuc, HandComputedCases) {
  // perfect and inverse
  EXPECT_DOUBLE_EQ(*roc_auc({0.1, 0.2, 0.8, 0.9}, labels({0, 0, 1, 1})), 1.0);
  EXPECT_DOUBLE_EQ(*roc_auc({0.1, 0.2, 0.8, 0.9}, labels({1, 1, 0, 0})), 0.0);
  // all tied: 1/2
  EXPECT_DOUBLE_EQ(*roc_auc({0.5, 0.5, 0.5, 0.5, 0.5}, labels({1, 0, 0, 1, 0})), 0.5);
  // positives {0.9, 0.5}, negatives {0.5, 0.1, 0.7}: 0.9 beats 3; 0.5 beats 0.1, ties 0.5,
  // loses to 0.7 -> U = 3 + 1.5 = 4.5 of 6 pairs
  EXPECT_DOUBLE_EQ(*roc_auc({0.9, 0.5, 0.5, 0.1, 0.7}, labels({1, 1, 0, 0, 0})), 0.75);
  // order of the input does not matter
  EXPECT_DOUBLE_EQ(*roc_auc({0.7, 0.1, 0.5, 0.5, 0.9}, labels({0, 0, 0, 1, 1})), 0.75);
  // binary score (friction_cone-like): positives {1,1,0}, negatives {1,0,0,0}
  // pairs: each positive 1 beats 3 zeros and ties one 1 -> 3.5 each; the positive 0 ties 3 -> 1.5
  EXPECT_DOUBLE_EQ(*roc_auc({1, 1, 0, 1, 0, 0, 0}, labels({1, 1, 1, 0, 0, 0, 0})), (3.5 + 3.5 + 1.5) / 12);
}

TEST(ValidationAuc, NanExcludedAndEmptyClasses) {
  // a NaN score is left out: same AUC as without it
  EXPECT_DOUBLE_EQ(*roc_auc({0.9, kNaN, 0.5, 0.5, 0.1, 0.7}, labels({1, 0, 1, 0, 0, 0})), 0.75);
  EXPECT_DOUBLE_EQ(*roc_auc({0.9, kNaN, 0.5, 0.5, 0.1, 0.7}, labels({1, 1, 1, 0, 0, 0})), 0.75);
  EXPECT_FALSE(roc_auc({0.3, 0.4}, labels({1, 1})).has_value());
  EXPECT_FALSE(roc_auc({0.3, 0.4}, labels({0, 0})).has_value());
  EXPECT_FALSE(roc_auc({}, {}).has_value());
  EXPECT_FALSE(roc_auc({0.3, kNaN}, labels({1, 0})).has_value());  // the only negative is NaN
  EXPECT_TRUE(roc_curve({0.3, 0.4}, labels({1, 1})).empty());
  EXPECT_GRASPMAP_ERROR(roc_auc({0.3, 0.4}, labels({1})), "2 scores", "1 labels");
}

TEST(ValidationAuc, CurveAreaEqualsAuc) {
  const std::vector<double> s = {0.9, 0.5, 0.5, 0.1, 0.7, 0.5, 0.2, 0.9};
  const std::vector<bool> y = labels({1, 1, 0, 0, 0, 1, 1, 0});
  const auto c = roc_curve(s, y);
  ASSERT_GE(c.size(), 2u);
  EXPECT_EQ(c.front().false_positive_rate, 0);
  EXPECT_EQ(c.front().true_positive_rate, 0);
  EXPECT_EQ(c.back().false_positive_rate, 1);
  EXPECT_EQ(c.back().true_positive_rate, 1);
  EXPECT_EQ(c.size(), 1u + 5u);  // 5 distinct scores
  EXPECT_NEAR(trapezoid(c), *roc_auc(s, y), 1e-15);
  // perfect: passes through (0, 1)
  const auto p = roc_curve({0.1, 0.2, 0.8, 0.9}, labels({0, 0, 1, 1}));
  bool corner = false;
  for (const RocPoint& q : p) corner |= q.false_positive_rate == 0 && q.true_positive_rate == 1;
  EXPECT_TRUE(corner);
}

TEST(ValidationAuc, MeasureDirections) {
  for (int m = 0; m < kMeasureCount; ++m)
    EXPECT_EQ(higher_is_better(Measure(m)), m != kCentroidDistance && m != kPush && m != kFrictionLoad)
        << measure_names()[m];
}

// ---- summary statistics

ValidationTrial fake_trial(const GraspMap& map, std::size_t cell, TrialOutcome outcome, TrialSource source) {
  ValidationTrial t;
  t.cell = map.cells[cell];
  t.decile = grade_decile(t.cell.measures[kGrade]);
  t.source = source;
  t.result.outcome = outcome;
  return t;
}

// n cells whose grades rise with the index: (i + 0.5) / n.
GraspMap rising_grades_map(int n) {
  std::vector<double> grades;
  for (int i = 0; i < n; ++i) grades.push_back((i + 0.5) / n);
  return make_map(grades);
}

TEST(ValidationSummary, RatesDecilesTopTenPercentAndAuc) {
  // 20 cells, grades 0.025, 0.075, ..., 0.975 (two per decile); the top 10 % = the 2 best cells.
  const GraspMap map = rising_grades_map(20);
  using O = TrialOutcome;
  std::vector<ValidationTrial> trials = {
      fake_trial(map, 0, O::Infeasible, TrialSource::Stratified),    // decile 0
      fake_trial(map, 1, O::NoGrasp, TrialSource::Stratified),       // decile 0
      fake_trial(map, 4, O::DroppedShake, TrialSource::Stratified),  // decile 2
      fake_trial(map, 10, O::Success, TrialSource::Stratified),      // decile 5
      fake_trial(map, 11, O::Slipped, TrialSource::Stratified),      // decile 5
      fake_trial(map, 18, O::Success, TrialSource::TopK),            // decile 9, top 10 %
      fake_trial(map, 19, O::Success, TrialSource::TopK),            // decile 9, top 10 %
  };
  for (std::size_t i = 0; i < trials.size(); ++i) trials[i].index = i;
  const ValidationSummary s = summarize_validation(map, trials);
  EXPECT_EQ(s.all.trials, 7);
  EXPECT_EQ(s.all.feasible, 6);
  EXPECT_EQ(s.all.successes, 3);
  EXPECT_DOUBLE_EQ(*s.all.rate(), 3.0 / 7);
  EXPECT_DOUBLE_EQ(*s.all.feasible_rate(), 0.5);
  EXPECT_EQ(s.outcomes.at("success"), 3);
  EXPECT_EQ(s.outcomes.at("infeasible"), 1);
  EXPECT_EQ(s.outcomes.at("dropped_lift"), 0);
  EXPECT_EQ(s.deciles[0].trials, 2);
  EXPECT_EQ(s.deciles[0].feasible, 1);
  EXPECT_DOUBLE_EQ(*s.deciles[0].rate(), 0.0);
  EXPECT_DOUBLE_EQ(*s.deciles[5].rate(), 0.5);
  EXPECT_FALSE(s.deciles[1].rate().has_value());
  EXPECT_EQ(s.map_cells_per_decile[3], 2);
  EXPECT_EQ(s.top10_percent_cells, 2);
  EXPECT_EQ(s.top10_percent.trials, 2);
  EXPECT_EQ(s.top10_percent.successes, 2);
  EXPECT_DOUBLE_EQ(*s.top10_success_estimate, 1.0);  // both top 10 % cells tried (census)
  EXPECT_DOUBLE_EQ(*s.top10_feasible_estimate, 1.0);
  EXPECT_EQ(s.top_k.trials, 2);
  EXPECT_EQ(s.stratified.trials, 5);
  ASSERT_EQ(s.auc.size(), std::size_t(kMeasureCount));
  // feasible: grades 0.075 (fail), 0.225 (fail), 0.525 (ok), 0.575 (fail), 0.925 (ok), 0.975 (ok)
  // positives {0.525, 0.925, 0.975} vs negatives {0.075, 0.225, 0.575}: 2 + 3 + 3 = 8 of 9
  EXPECT_DOUBLE_EQ(*s.auc[kGrade].auc, 8.0 / 9);
  EXPECT_EQ(s.auc[kGrade].positives, 3);
  EXPECT_EQ(s.auc[kGrade].negatives, 3);
  EXPECT_DOUBLE_EQ(*s.auc[kCentroidDistance].auc, 1.0 / 9);  // 1 - grade: reported as is
  EXPECT_FALSE(s.auc[kCentroidDistance].higher_is_better);
  EXPECT_DOUBLE_EQ(*s.auc[kAlignmentMean].auc, 0.5);
  EXPECT_FALSE(s.auc[kEpsilonL1].auc.has_value());  // NaN everywhere
  EXPECT_EQ(s.auc[kEpsilonL1].positives, 0);
}

TEST(ValidationSummary, TableCollisionsAreNotFeasibleAndTheTableIsStored) {
  const GraspMap map = rising_grades_map(20);
  using O = TrialOutcome;
  std::vector<ValidationTrial> trials = {
      fake_trial(map, 2, O::TableCollision, TrialSource::Stratified),  // a placement failure
      fake_trial(map, 3, O::NoGrasp, TrialSource::Stratified),
      fake_trial(map, 19, O::Success, TrialSource::TopK),
  };
  for (std::size_t i = 0; i < trials.size(); ++i) trials[i].index = i;
  const ValidationSummary s = summarize_validation(map, trials);
  EXPECT_EQ(s.all.trials, 3);
  EXPECT_EQ(s.all.feasible, 2);
  EXPECT_EQ(s.outcomes.at("table_collision"), 1);
  EXPECT_EQ(s.auc[kGrade].negatives, 1);  // the no_grasp only
  ValidationRun run;
  run.trials = trials;
  run.summary = s;
  ValidationInfo info;
  info.table.used = true;
  info.table.note = "the map's support plane";
  info.table.plane = SupportPlane{Eigen::Vector3d::UnitZ(), 0.05};
  info.table.settle_shift = 0.0001;
  const auto summary =
      nlohmann::json::parse(cli::validation_summary_json(map, run, ValidationParams{}, info));
  EXPECT_EQ(summary["table"]["used"], true);
  EXPECT_EQ(summary["table"]["note"], "the map's support plane");
  EXPECT_EQ(summary["table"]["normal"], nlohmann::json::array({0.0, 0.0, 1.0}));
  EXPECT_EQ(summary["table"]["offset"], 0.05);
  EXPECT_EQ(summary["table"]["settle_shift"], 0.0001);
  EXPECT_EQ(
      cli::table_text(info.table),
      "0.0000 x + 0.0000 y + 1.0000 z + 0.0500 = 0 (the map's support plane); the object settled on it by "
      "0.10 mm, 0.00 deg");
  info.table = TableInfo{false, "--no-table", std::nullopt, 0, 0};
  EXPECT_EQ(cli::table_text(info.table), "none: --no-table (free-floating trials)");
}

TEST(ValidationSummary, TopTenPercentEstimateWeighsTheSampleByTheCellsItStandsFor) {
  // 100 cells: the top 10 % are cells 90..99 (grade rises with the index). Top-k: 99, 98 (one
  // success, one infeasible); the sample: 4 of the other 8 (2 successes, 1 infeasible, 1 drop).
  const GraspMap map = rising_grades_map(100);
  using O = TrialOutcome;
  std::vector<ValidationTrial> trials = {
      fake_trial(map, 5, O::Success, TrialSource::Stratified),   // not in the top 10 %: ignored
      fake_trial(map, 91, O::Success, TrialSource::Stratified),  // stratified: not in the estimate
      fake_trial(map, 92, O::Success, TrialSource::Top10Sample),
      fake_trial(map, 93, O::Infeasible, TrialSource::Top10Sample),
      fake_trial(map, 95, O::Success, TrialSource::Top10Sample),
      fake_trial(map, 96, O::DroppedShake, TrialSource::Top10Sample),
      fake_trial(map, 98, O::Infeasible, TrialSource::TopK),
      fake_trial(map, 99, O::Success, TrialSource::TopK),
  };
  const ValidationSummary s = summarize_validation(map, trials);
  EXPECT_EQ(s.top10_percent_cells, 10);
  EXPECT_EQ(s.top10_percent.trials, 6);
  EXPECT_EQ(s.top10_percent.successes, 3);
  EXPECT_EQ(s.top10_sample.trials, 4);
  // (1 + 8 * 2/4) / 10 = 0.5 successes; (1 + 8 * 3/4) / 10 = 0.7 feasible.
  EXPECT_DOUBLE_EQ(*s.top10_success_estimate, 0.5);
  EXPECT_DOUBLE_EQ(*s.top10_feasible_estimate, 0.7);
  // No sample and top-k short of the top 10 %: no estimate.
  trials.erase(trials.begin() + 2, trials.begin() + 6);
  EXPECT_FALSE(summarize_validation(map, trials).top10_success_estimate.has_value());
}

// ---- the runner, with a fake trial

// A deterministic fake: the outcome and slip are a function of the pose only; each worker has
// state (a scratch buffer it overwrites) so shared state would show up as differences.
TrialFunctionFactory fake_factory(std::atomic<int>* workers = nullptr) {
  return [workers]() -> TrialFunction {
    if (workers) ++*workers;
    auto scratch = std::make_shared<std::vector<double>>();
    return [scratch](const Eigen::Isometry3d& pose, TrialRecord* record) {
      scratch->assign(100, pose.translation().x());
      double acc = 0;
      for (double& v : *scratch) acc = std::sin(acc + v * 1000.0);
      TrialResult r;
      const double g = Eigen::Quaterniond(pose.linear()).w() + pose.translation().x() * 10;
      r.outcome = acc > 0.3 ? TrialOutcome::Success
                            : (acc > -0.5 ? TrialOutcome::DroppedHold : TrialOutcome::Infeasible);
      r.slip = std::abs(acc) * 0.01 + g * 1e-9;
      r.pads_in_contact = acc > 0 ? 2 : 1;
      r.sim_time = 3.5;
      r.detail = r.success() ? "" : "fake, with a comma";
      if (record) {
        for (int i = 0; i < 3; ++i) {
          record->time.push_back(0.02 * i);
          record->phase.push_back("close");
          record->object.push_back(Eigen::Isometry3d::Identity());
          record->wrist.push_back(pose);
          record->pads.push_back({pose.translation(), -pose.translation()});
        }
      }
      return r;
    };
  };
}

bool same(const TrialResult& a, const TrialResult& b) {
  return a.outcome == b.outcome && a.slip == b.slip && a.pads_in_contact == b.pads_in_contact &&
         a.sim_time == b.sim_time && a.detail == b.detail;
}

std::vector<Eigen::Isometry3d> poses_of(const GraspMap& map) {
  std::vector<Eigen::Isometry3d> poses;
  for (const MapCell& c : map.cells) poses.push_back(object_from_wrist(c));
  return poses;
}

TEST(ValidationRunner, ResultsByIndexForAnyThreadCount) {
  std::vector<double> grades;
  for (int i = 0; i < 150; ++i) grades.push_back(std::fmod(i * 0.137, 1.0));
  const std::vector<Eigen::Isometry3d> poses = poses_of(make_map(grades));
  // reference: sequential, one worker
  std::vector<TrialResult> reference;
  {
    const TrialFunction f = fake_factory()();
    for (const auto& p : poses) reference.push_back(f(p, nullptr));
  }
  for (int threads : {1, 2, 3, 8}) {
    std::atomic<int> workers{0};
    TrialRunParams rp;
    rp.threads = threads;
    std::int64_t last = 0, calls = 0;
    rp.progress = [&](ProgressStage stage, std::int64_t done, std::int64_t total) {
      EXPECT_EQ(stage, ProgressStage::PhysicsTrials);
      EXPECT_EQ(total, 150);
      EXPECT_EQ(done, calls == 0 ? 0 : last + 1);  // from 0, serialised, counted once each
      last = done;
      ++calls;
      return true;
    };
    const std::vector<TrialResult> r = run_trials(poses, fake_factory(&workers), rp);
    ASSERT_EQ(r.size(), reference.size());
    for (std::size_t i = 0; i < r.size(); ++i)
      EXPECT_TRUE(same(r[i], reference[i])) << "trial " << i << ", " << threads << " threads";
    EXPECT_EQ(calls, 151);  // (0 of 150), then one per trial
    EXPECT_GE(workers.load(), 1);
    EXPECT_LE(workers.load(), threads);
  }
}

TEST(ValidationRunner, ReturningFalseFromProgressCancelsTheTrials) {
  std::vector<double> grades;
  for (int i = 0; i < 150; ++i) grades.push_back(std::fmod(i * 0.137, 1.0));
  const std::vector<Eigen::Isometry3d> poses = poses_of(make_map(grades));
  for (std::int64_t stop_at : {0, 10}) {
    TrialRunParams rp;
    rp.threads = 2;
    std::int64_t calls = 0, last = -1;
    rp.progress = [&](ProgressStage stage, std::int64_t done, std::int64_t) {
      EXPECT_EQ(stage, ProgressStage::PhysicsTrials);
      ++calls;
      last = done;
      return done < stop_at;
    };
    try {
      run_trials(poses, fake_factory(), rp);
      ADD_FAILURE() << "not cancelled";
    } catch (const Cancelled& e) {
      EXPECT_STREQ(e.what(), "physics trials cancelled");
    }
    EXPECT_EQ(last, stop_at);  // not called again once it refused
    EXPECT_EQ(calls, stop_at + 1);
  }
}

TEST(ValidationRunner, RecordsAndErrors) {
  const std::vector<Eigen::Isometry3d> poses = poses_of(make_map({0.1, 0.2, 0.3, 0.4, 0.5, 0.6}));
  TrialRunParams rp;
  rp.threads = 2;
  rp.record_stride = 7;
  rp.record = [](std::size_t i) { return i == 2 || i == 4; };
  std::mutex m;
  std::set<std::size_t> recorded;
  rp.on_record = [&](std::size_t i, const TrialRecord& rec, const TrialResult&) {
    std::lock_guard<std::mutex> lock(m);
    recorded.insert(i);
    EXPECT_EQ(rec.stride, 7);
    EXPECT_EQ(rec.time.size(), 3u);
    EXPECT_TRUE(rec.wrist[0].isApprox(poses[i]));
  };
  run_trials(poses, fake_factory(), rp);
  EXPECT_EQ(recorded, (std::set<std::size_t>{2, 4}));

  // a failing trial: its exception comes out of run_trials
  TrialFunctionFactory failing = [] {
    return TrialFunction([](const Eigen::Isometry3d& pose, TrialRecord*) -> TrialResult {
      if (pose.translation().x() > 0.0025) throw Error("fake trial failed");
      return {};
    });
  };
  EXPECT_GRASPMAP_ERROR(run_trials(poses, failing, TrialRunParams{}), "fake trial failed");
  EXPECT_GRASPMAP_ERROR(run_trials(poses, TrialFunctionFactory{}, TrialRunParams{}), "no trial function");
}

TEST(ValidationRunner, OutputsIdenticalForAnyThreadCount) {
  std::vector<double> grades;
  for (int i = 0; i < 300; ++i) grades.push_back(std::fmod(i * 0.0731 + 0.01, 1.0));
  const GraspMap map = make_map(grades);
  ValidationParams params;
  params.selection.stratified = 40;
  params.selection.top_k = 5;
  params.selection.top10_sample = 10;
  params.record_trial = 3;
  ValidationInfo info;
  info.map_file = "fake.h5";
  info.object_file = "fake <object>.obj";
  info.gripper_name = "fake";
  info.geometry = "none";
  test::TempDir dir;
  std::string csv[2], trials_json[2];
  for (int k = 0; k < 2; ++k) {
    params.threads = k == 0 ? 1 : 3;
    const std::string out = dir.file("out" + std::to_string(k));
    const ValidationRun run =
        run_validation(map, fake_factory(), params, cli::trial_record_writer(map, out + "/records"));
    ASSERT_EQ(run.trials.size(), 55u);
    for (std::size_t i = 0; i < run.trials.size(); ++i) {
      EXPECT_EQ(run.trials[i].index, i);
      if (i > 0) {
        EXPECT_LT(run.trials[i - 1].cell.cell_id, run.trials[i].cell.cell_id);
      }
    }
    cli::write_validation_outputs(map, run, params, info, out);
    EXPECT_EQ(
        test::TempDir::entries_of(out),
        (std::vector<std::string>{"records", "report.html", "summary.json", "trials.csv", "trials.json"}));
    EXPECT_EQ(test::TempDir::entries_of(out + "/records"), std::vector<std::string>{"trial_3.json"});
    csv[k] = slurp(out + "/trials.csv");
    trials_json[k] = slurp(out + "/trials.json");

    const auto summary = nlohmann::json::parse(slurp(out + "/summary.json"));
    EXPECT_EQ(summary["trials"], 55);
    EXPECT_EQ(summary["top10_sample"]["trials"], 10);
    EXPECT_EQ(summary["successes"].get<int>(), run.summary.all.successes);
    for (const char* key :
         {"feasible", "success_rate", "success_rate_feasible", "auc", "deciles", "top10_percent", "top_k",
          "wall_time_s", "trials_per_second", "parameters", "outcomes"})
      EXPECT_TRUE(summary.contains(key)) << key;
    EXPECT_EQ(summary["auc"]["centroid_distance"]["direction"], "lower_is_better");
    EXPECT_EQ(summary["auc"]["grade"]["direction"], "higher_is_better");
    EXPECT_TRUE(summary["auc"]["epsilon_l1"]["auc"].is_null());
    EXPECT_EQ(summary["deciles"].size(), 10u);
    EXPECT_EQ(summary["parameters"]["physics"]["object_mass"], 0.2);
    EXPECT_EQ(summary["parameters"]["seed"], 1);

    const std::string html = slurp(out + "/report.html");
    EXPECT_NE(html.find("<svg"), std::string::npos);
    EXPECT_NE(html.find("<polyline"), std::string::npos);  // a ROC curve
    EXPECT_EQ(html.find("<script"), std::string::npos);
    EXPECT_NE(html.find("fake &lt;object&gt;.obj"), std::string::npos);  // escaped

    const auto rec = nlohmann::json::parse(slurp(out + "/records/trial_3.json"));
    EXPECT_EQ(rec["trial"], 3);
    EXPECT_EQ(rec["grasp"]["cell_id"], run.trials[3].cell.cell_id);
    EXPECT_EQ(rec["quaternion_order"], "wxyz");
    EXPECT_EQ(rec["samples"].size(), 3u);
  }
  EXPECT_EQ(csv[0], csv[1]);
  EXPECT_EQ(trials_json[0], trials_json[1]);

  // trials.csv: header, one line per trial; quaternion order in the header; NaN -> empty field;
  // text with a comma quoted
  std::istringstream lines(csv[0]);
  std::string header, first;
  std::getline(lines, header);
  EXPECT_EQ(
      header.rfind("trial,cell_id,source,decile,pos_x,pos_y,pos_z,quat_w,quat_x,quat_y,quat_z,grade,", 0),
      0u);
  EXPECT_NE(header.find(",outcome,detail,slip,pads_in_contact,sim_time"), std::string::npos);
  EXPECT_EQ(std::count(csv[0].begin(), csv[0].end(), '\n'), 56);
  EXPECT_NE(csv[0].find(",top10_sample,"), std::string::npos);
  EXPECT_NE(csv[0].find("\"fake, with a comma\""), std::string::npos);
  EXPECT_NE(csv[0].find(",,"), std::string::npos);
  // the quaternion written is the cell's, w first
  const auto tj = nlohmann::json::parse(trials_json[0]);
  EXPECT_EQ(tj["quaternion_order"], "wxyz");
  const auto& grasp = tj["trials"][0]["grasp"];  // the shape of docs/schemas/grasp.schema.json
  const MapCell* c = find_cell(map, grasp["cell_id"].get<std::int64_t>());
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(grasp["object_frame"]["quaternion_wxyz"][0].get<double>(), c->rotation.w());
  EXPECT_EQ(grasp["object_frame"]["quaternion_wxyz"][3].get<double>(), c->rotation.z());
  EXPECT_EQ(grasp["object_frame"]["position"][1].get<double>(), c->position.y());
  EXPECT_TRUE(grasp["measures"]["epsilon_l1"].is_null());

  // bad inputs
  EXPECT_GRASPMAP_ERROR(run_validation(GraspMap{}, fake_factory(), params), "no graspable cells");
  params.record_trial = 55;
  EXPECT_GRASPMAP_ERROR(run_validation(map, fake_factory(), params), "ValidationParams::record_trial:", "55");
}

}  // namespace
}  // namespace graspmap
