#include "graspmap/queries.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numeric>

#include "graspmap/error.hpp"

namespace graspmap {
namespace {

double rank_grade(const MapCell& c) {
  const double g = c.measures[kGrade];
  return std::isnan(g) ? -std::numeric_limits<double>::infinity() : g;
}

/// Strict weak order: higher grade first, then the more centred grasp (smaller push; NaN, from
/// maps written before the measure, as 0), then lower cell_id.
bool better(const MapCell* a, const MapCell* b) {
  const double ga = rank_grade(*a), gb = rank_grade(*b);
  if (ga != gb) return ga > gb;
  const double pa = std::isnan(a->measures[kPush]) ? 0 : a->measures[kPush];
  const double pb = std::isnan(b->measures[kPush]) ? 0 : b->measures[kPush];
  if (pa != pb) return pa < pb;
  return a->cell_id < b->cell_id;
}

/// Indices of map.cells in ascending cell_id order (the cells are normally sorted already).
std::vector<const MapCell*> by_cell_id(const GraspMap& map) {
  std::vector<const MapCell*> out;
  out.reserve(map.cells.size());
  for (const MapCell& c : map.cells) out.push_back(&c);
  if (!std::is_sorted(out.begin(), out.end(),
                      [](const MapCell* a, const MapCell* b) { return a->cell_id < b->cell_id; }))
    std::stable_sort(out.begin(), out.end(),
                     [](const MapCell* a, const MapCell* b) { return a->cell_id < b->cell_id; });
  return out;
}

template <class T>
bool same_bits(const T* a, const T* b, std::size_t n) {
  return n == 0 || std::memcmp(a, b, n * sizeof(T)) == 0;
}

bool identical(const MapCell& a, const MapCell& b) {
  return same_bits(a.measures.data(), b.measures.data(), a.measures.size()) &&
         same_bits(a.position.data(), b.position.data(), 3) &&
         same_bits(a.rotation.coeffs().data(), b.rotation.coeffs().data(), 4) &&
         a.finger_support == b.finger_support && a.finger_travel.size() == b.finger_travel.size() &&
         same_bits(a.finger_travel.data(), b.finger_travel.data(), a.finger_travel.size());
}

std::string describe(const GridSpec& g) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "origin (%.9g, %.9g, %.9g), resolution %.9g, dims %dx%dx%d, %d orientations",
                g.origin.x(), g.origin.y(), g.origin.z(), g.resolution, g.dims.x(), g.dims.y(), g.dims.z(),
                g.orientation_count);
  return buf;
}

}  // namespace

std::vector<const MapCell*> best_cells(const GraspMap& map, int k) {
  return best_cells(map, k, CellFilter{});
}

std::vector<const MapCell*> best_cells(const GraspMap& map, int k, const CellFilter& filter) {
  std::vector<const MapCell*> all;
  if (k <= 0) return all;
  all.reserve(map.cells.size());
  for (const MapCell& c : map.cells)
    if (!(filter.observed_only && c.unobserved != 0)) all.push_back(&c);
  const std::size_t n = std::min<std::size_t>(std::size_t(k), all.size());
  std::partial_sort(all.begin(), all.begin() + std::ptrdiff_t(n), all.end(), better);
  all.resize(n);
  return all;
}

const MapCell* find_cell(const GraspMap& map, std::int64_t cell_id) {
  const auto it = std::lower_bound(map.cells.begin(), map.cells.end(), cell_id,
                                   [](const MapCell& c, std::int64_t id) { return c.cell_id < id; });
  if (it != map.cells.end() && it->cell_id == cell_id) return &*it;
  // Fall back to a scan for maps whose cells were not sorted.
  for (const MapCell& c : map.cells)
    if (c.cell_id == cell_id) return &c;
  return nullptr;
}

MapSummary summarize(const GraspMap& map, int top_k) {
  MapSummary s;
  s.counts = map.counts;
  s.cells = std::int64_t(map.cells.size());
  s.timings = map.timings;
  double sum = 0;
  std::int64_t n = 0;
  for (const MapCell& c : map.cells) {
    s.cells_unobserved += c.unobserved != 0;
    const double g = c.measures[kGrade];
    if (std::isnan(g)) continue;
    const int bin = std::clamp(int(std::floor(g * 10)), 0, 9);
    ++s.grade_histogram[std::size_t(bin)];
    if (n == 0) s.grade_min = s.grade_max = g;
    s.grade_min = std::min(s.grade_min, g);
    s.grade_max = std::max(s.grade_max, g);
    sum += g;
    ++n;
  }
  if (n > 0) s.grade_mean = sum / double(n);
  for (const MapCell* c : best_cells(map, top_k)) s.top_cells.push_back(*c);
  return s;
}

MapComparison compare_maps(const GraspMap& a, const GraspMap& b) {
  const GridSpec &ga = a.grid, &gb = b.grid;
  const double tol = 1e-9 * std::max(std::abs(ga.resolution), std::abs(gb.resolution));
  const bool same = ga.dims == gb.dims && ga.orientation_count == gb.orientation_count &&
                    std::abs(ga.resolution - gb.resolution) <= tol &&
                    (ga.origin - gb.origin).cwiseAbs().maxCoeff() <= tol;
  if (!same) throw Error("maps are on different grids: A has " + describe(ga) + "; B has " + describe(gb));

  MapComparison r;
  r.same_grid = true;
  r.a_graspable = std::int64_t(a.cells.size());
  r.b_graspable = std::int64_t(b.cells.size());

  const std::vector<const MapCell*> sa = by_cell_id(a), sb = by_cell_id(b);
  double b_total = 0, b_shared = 0;
  for (const MapCell* c : sb) b_total += std::isnan(c->measures[kGrade]) ? 0 : c->measures[kGrade];
  std::size_t i = 0;
  for (const MapCell* cb : sb) {
    while (i < sa.size() && sa[i]->cell_id < cb->cell_id) ++i;
    if (i < sa.size() && sa[i]->cell_id == cb->cell_id) {
      ++r.shared;
      if (!std::isnan(cb->measures[kGrade])) b_shared += cb->measures[kGrade];
      if (!identical(*sa[i], *cb)) ++r.shared_different;
    }
  }
  r.shared_identical = r.shared_different == 0;
  if (r.b_graspable == 0) {  // no cell of B to find: the recalls are 0 / 0, undefined
    r.recall = r.weighted_recall = r.top10_recall = std::numeric_limits<double>::quiet_NaN();
  } else {
    r.recall = double(r.shared) / double(r.b_graspable);
    r.weighted_recall = b_total > 0 ? b_shared / b_total : r.recall;
    const int top = int(std::max<std::int64_t>(1, (r.b_graspable + 9) / 10));
    const std::vector<const MapCell*> best = best_cells(b, top);
    std::int64_t found = 0;
    for (const MapCell* c : best) {
      const auto it = std::lower_bound(sa.begin(), sa.end(), c->cell_id,
                                       [](const MapCell* x, std::int64_t id) { return x->cell_id < id; });
      if (it != sa.end() && (*it)->cell_id == c->cell_id) ++found;
    }
    r.top10_recall = double(found) / double(best.size());
  }
  return r;
}

Eigen::Isometry3d object_from_wrist(const MapCell& cell) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = cell.rotation.normalized().toRotationMatrix();
  t.translation() = cell.position;
  return t;
}

Eigen::Isometry3d cell_pose_in_input(const GraspMap& map, const MapCell& cell) {
  Eigen::Isometry3d input_from_object;
  input_from_object.matrix() = map.input_from_object;
  return input_from_object * object_from_wrist(cell);
}

}  // namespace graspmap
