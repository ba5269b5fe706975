// Validation statistics: ROC AUC (Mann-Whitney U with ties counted 1/2), ROC curves, success
// rates by grade decile, top 10 % and top-k.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_set>

#include "graspmap/error.hpp"
#include "graspmap/queries.hpp"
#include "graspmap/validation.hpp"

namespace graspmap {

namespace {

struct Scored {
  double score;
  bool positive;
};

std::vector<Scored> finite_scores(const std::vector<double>& scores, const std::vector<bool>& positive,
                                  std::size_t& n_pos, std::size_t& n_neg) {
  if (scores.size() != positive.size())
    throw Error(fmt::format("roc: {} scores but {} labels", scores.size(), positive.size()));
  std::vector<Scored> s;
  s.reserve(scores.size());
  n_pos = n_neg = 0;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    if (!std::isfinite(scores[i])) continue;
    s.push_back({scores[i], bool(positive[i])});
    (positive[i] ? n_pos : n_neg) += 1;
  }
  return s;
}

}  // namespace

std::optional<double> roc_auc(const std::vector<double>& scores, const std::vector<bool>& positive) {
  std::size_t n_pos = 0, n_neg = 0;
  std::vector<Scored> s = finite_scores(scores, positive, n_pos, n_neg);
  if (n_pos == 0 || n_neg == 0) return std::nullopt;
  std::sort(s.begin(), s.end(), [](const Scored& a, const Scored& b) { return a.score < b.score; });
  // U = sum over positives of (negatives below) + 1/2 (negatives tied). Counted per tie group in
  // integers (twice U, to keep the halves exact).
  std::uint64_t twice_u = 0, negatives_below = 0;
  for (std::size_t i = 0; i < s.size();) {
    std::size_t j = i;
    std::uint64_t pos = 0, neg = 0;
    while (j < s.size() && s[j].score == s[i].score) (s[j++].positive ? pos : neg) += 1;
    twice_u += pos * (2 * negatives_below + neg);
    negatives_below += neg;
    i = j;
  }
  return double(twice_u) / (2.0 * double(n_pos) * double(n_neg));
}

std::vector<RocPoint> roc_curve(const std::vector<double>& scores, const std::vector<bool>& positive) {
  std::size_t n_pos = 0, n_neg = 0;
  std::vector<Scored> s = finite_scores(scores, positive, n_pos, n_neg);
  if (n_pos == 0 || n_neg == 0) return {};
  std::sort(s.begin(), s.end(), [](const Scored& a, const Scored& b) { return a.score > b.score; });
  std::vector<RocPoint> curve{{0, 0}};
  std::size_t tp = 0, fp = 0;
  for (std::size_t i = 0; i < s.size();) {
    std::size_t j = i;
    while (j < s.size() && s[j].score == s[i].score) (s[j++].positive ? tp : fp) += 1;
    curve.push_back({double(fp) / double(n_neg), double(tp) / double(n_pos)});
    i = j;
  }
  return curve;
}

bool higher_is_better(Measure measure) { return measure != kCentroidDistance; }

std::optional<double> RateStats::rate() const {
  if (trials == 0) return std::nullopt;
  return double(successes) / double(trials);
}

std::optional<double> RateStats::feasible_rate() const {
  if (feasible == 0) return std::nullopt;
  return double(successes) / double(feasible);
}

namespace {
void add(RateStats& s, const TrialResult& r) {
  ++s.trials;
  s.feasible += r.feasible();
  s.successes += r.success();
}
}  // namespace

ValidationSummary summarize_validation(const GraspMap& map, const std::vector<ValidationTrial>& trials) {
  ValidationSummary sum;
  for (const MapCell& c : map.cells) {
    const int d = grade_decile(c.measures[kGrade]);
    if (d >= 0) ++sum.map_cells_per_decile[std::size_t(d)];
  }
  std::unordered_set<std::int64_t> top_ids;
  for (const MapCell* c : top10_percent_cells(map)) top_ids.insert(c->cell_id);
  sum.top10_percent_cells = std::int64_t(top_ids.size());
  RateStats census;  // top-k trials among the top 10 %

  for (const char* name : {"success", "infeasible", "no_grasp", "dropped_lift", "dropped_hold",
                           "dropped_shake", "slipped", "table_collision"})
    sum.outcomes[name] = 0;
  for (const ValidationTrial& t : trials) {
    add(sum.all, t.result);
    ++sum.outcomes[to_string(t.result.outcome)];
    const int d = grade_decile(t.cell.measures[kGrade]);
    if (d >= 0) add(sum.deciles[std::size_t(d)], t.result);
    const bool in_top = top_ids.count(t.cell.cell_id) > 0;
    switch (t.source) {
      case TrialSource::TopK:
        add(sum.top_k, t.result);
        if (in_top) add(census, t.result);
        break;
      case TrialSource::Top10Sample:
        add(sum.top10_sample, t.result);
        break;
      case TrialSource::Stratified:
        add(sum.stratified, t.result);
        break;
    }
    if (in_top && t.source != TrialSource::Stratified) add(sum.top10_percent, t.result);
  }
  // Two strata: the top-k cells of the top 10 % (all tried) and the others (sampled).
  const std::int64_t rest = sum.top10_percent_cells - census.trials;
  const RateStats& sample = sum.top10_sample;
  if (sum.top10_percent_cells > 0 && (rest == 0 || sample.trials > 0)) {
    const double n = double(sum.top10_percent_cells);
    const double f = rest == 0 ? 0.0 : double(rest) / double(sample.trials);
    sum.top10_success_estimate = (double(census.successes) + f * double(sample.successes)) / n;
    sum.top10_feasible_estimate = (double(census.feasible) + f * double(sample.feasible)) / n;
  }

  std::vector<bool> success;
  std::vector<const ValidationTrial*> feasible;
  for (const ValidationTrial& t : trials)
    if (t.result.feasible()) {
      feasible.push_back(&t);
      success.push_back(t.result.success());
    }
  for (int m = 0; m < kMeasureCount; ++m) {
    MeasureAuc a;
    a.measure = Measure(m);
    a.higher_is_better = higher_is_better(a.measure);
    std::vector<double> values;
    values.reserve(feasible.size());
    for (std::size_t i = 0; i < feasible.size(); ++i) {
      const double v = feasible[i]->cell.measures[std::size_t(m)];
      values.push_back(v);
      if (std::isfinite(v)) (success[i] ? a.positives : a.negatives) += 1;
    }
    a.auc = roc_auc(values, success);
    sum.auc.push_back(a);
  }
  return sum;
}

}  // namespace graspmap
