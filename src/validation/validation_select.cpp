// Trial selection for `graspmap validate`: the top-k cells, a uniform sample of the rest of the
// top 10 %, and a grade-stratified random draw.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

#include "graspmap/error.hpp"
#include "graspmap/queries.hpp"
#include "graspmap/validation.hpp"

namespace graspmap {

const char* to_string(TrialSource source) {
  switch (source) {
    case TrialSource::TopK:
      return "top_k";
    case TrialSource::Top10Sample:
      return "top10_sample";
    case TrialSource::Stratified:
      break;
  }
  return "stratified";
}

std::vector<const MapCell*> top10_percent_cells(const GraspMap& map) {
  if (map.cells.empty()) return {};
  const std::size_t n = std::max<std::size_t>(1, (map.cells.size() + 9) / 10);
  return best_cells(map, int(std::min<std::size_t>(n, std::size_t(std::numeric_limits<int>::max()))));
}

int grade_decile(double grade) {
  if (std::isnan(grade)) return -1;
  if (!(grade > 0)) return 0;
  if (grade >= 1) return 9;
  return std::clamp(int(std::floor(grade * 10.0)), 0, 9);
}

std::uint64_t uniform_index(std::mt19937_64& rng, std::uint64_t n) {
  if (n == 0) throw Error("uniform_index: n must be > 0");
  // Accept raw values below the largest multiple of n (2^64 - (2^64 mod n)), so every residue
  // is equally likely.
  const std::uint64_t limit = std::uint64_t(0) - (std::uint64_t(0) - n) % n;  // 0 means 2^64
  for (;;) {
    const std::uint64_t r = rng();
    if (limit == 0 || r < limit) return r % n;
  }
}

namespace {

// Shares of `total` over bins with capacities `capacity` (0 for empty bins): equal shares, a bin
// that cannot fill its share gives all it has and the others share the rest; the remainder of
// an uneven split goes to the lowest bins. Sum = min(total, sum of capacities).
std::array<std::size_t, 10> allocate(std::size_t total, const std::array<std::size_t, 10>& capacity) {
  std::array<std::size_t, 10> quota{};
  std::array<bool, 10> open{};
  for (int b = 0; b < 10; ++b) open[b] = capacity[b] > 0;
  std::size_t remaining = total;
  for (;;) {
    std::size_t n_open = 0;
    for (bool o : open) n_open += o;
    if (n_open == 0 || remaining == 0) break;
    const std::size_t base = remaining / n_open, extra = remaining % n_open;
    // Bins that cannot take the share they would get are filled and closed; then share again.
    bool closed_any = false;
    std::size_t rank = 0;
    for (int b = 0; b < 10; ++b) {
      if (!open[b]) continue;
      const std::size_t share = base + (rank++ < extra ? 1 : 0);
      if (capacity[b] - quota[b] <= share) {
        remaining -= capacity[b] - quota[b];
        quota[b] = capacity[b];
        open[b] = false;
        closed_any = true;
      }
    }
    if (closed_any) continue;
    rank = 0;
    for (int b = 0; b < 10; ++b) {
      if (!open[b]) continue;
      quota[b] += base + (rank++ < extra ? 1 : 0);
    }
    break;
  }
  return quota;
}

}  // namespace

std::vector<SelectedCell> select_trial_cells(const GraspMap& map, const TrialSelectionParams& params) {
  if (params.stratified < 0)
    throw Error(fmt::format("trial selection: stratified trials must be >= 0, got {}", params.stratified));
  if (params.top_k < 0) throw Error(fmt::format("trial selection: top_k must be >= 0, got {}", params.top_k));
  if (params.top10_sample < 0)
    throw Error(fmt::format("trial selection: top10_sample must be >= 0, got {}", params.top10_sample));

  std::vector<SelectedCell> out;
  std::unordered_set<std::int64_t> taken;
  for (const MapCell* c : best_cells(map, params.top_k)) {
    if (std::isnan(c->measures[kGrade])) continue;  // NaN grades rank last: not a "top" cell
    out.push_back({c, TrialSource::TopK, grade_decile(c->measures[kGrade])});
    taken.insert(c->cell_id);
  }

  std::mt19937_64 rng(params.seed);
  // A uniform sample of the other top 10 % cells, in best_cells order before the draw.
  std::vector<const MapCell*> top;
  for (const MapCell* c : top10_percent_cells(map))
    if (!std::isnan(c->measures[kGrade]) && !taken.count(c->cell_id)) top.push_back(c);
  const std::size_t n_top = std::min(top.size(), std::size_t(params.top10_sample));
  for (std::size_t i = 0; i < n_top; ++i) {
    const std::size_t j = i + std::size_t(uniform_index(rng, top.size() - i));
    std::swap(top[i], top[j]);
    out.push_back({top[i], TrialSource::Top10Sample, grade_decile(top[i]->measures[kGrade])});
    taken.insert(top[i]->cell_id);
  }

  // The pool, by decile, in cell_id order (map.cells is sorted by cell_id).
  std::array<std::vector<const MapCell*>, 10> bins;
  for (const MapCell& c : map.cells) {
    const int d = grade_decile(c.measures[kGrade]);
    if (d < 0 || taken.count(c.cell_id)) continue;
    bins[std::size_t(d)].push_back(&c);
  }
  std::array<std::size_t, 10> capacity{};
  for (int b = 0; b < 10; ++b) capacity[b] = bins[b].size();
  const std::array<std::size_t, 10> quota = allocate(std::size_t(params.stratified), capacity);

  for (int b = 0; b < 10; ++b) {
    std::vector<const MapCell*>& pool = bins[b];
    // Partial Fisher-Yates: the first quota[b] entries become a uniform sample without replacement.
    for (std::size_t i = 0; i < quota[b]; ++i) {
      const std::size_t j = i + std::size_t(uniform_index(rng, pool.size() - i));
      std::swap(pool[i], pool[j]);
      out.push_back({pool[i], TrialSource::Stratified, b});
    }
  }
  std::sort(out.begin(), out.end(),
            [](const SelectedCell& a, const SelectedCell& b) { return a.cell->cell_id < b.cell->cell_id; });
  return out;
}

}  // namespace graspmap
