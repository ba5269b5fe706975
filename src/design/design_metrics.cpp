// The design metrics of a map and their aggregate over objects (docs/design.md, "Metrics").
#include "graspmap/design_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "graspmap/error.hpp"
#include "graspmap/so3_grid.hpp"

namespace graspmap {

namespace {

[[noreturn]] void refuse(const char* field, const std::string& range, double got) {
  std::string value = std::to_string(got);
  if (got == std::floor(got) && std::abs(got) < 1e15) value = std::to_string(std::int64_t(got));
  throw Error(std::string("DesignMetricParams::") + field + ": must be " + range + ", got " + value);
}

bool is_good(const std::vector<std::int64_t>& good, std::int64_t id) {
  return std::binary_search(good.begin(), good.end(), id);
}

/// Mean over good cells of the share of their grid neighbours (6 face-adjacent voxels at the same
/// orientation, and the nearest orientations at the same voxel) that are good too.
double pose_tolerance(const GraspMap& map, const std::vector<std::int64_t>& good, int neighbour_count) {
  if (good.empty()) return std::numeric_limits<double>::quiet_NaN();
  const GridSpec& grid = map.grid;
  const int n = grid.orientation_count;
  const std::vector<std::vector<int>> near = nearest_orientations(n, std::min(neighbour_count, n - 1));
  double sum = 0;
  for (const std::int64_t id : good) {
    const std::int64_t voxel = id / n;
    const int o = int(id % n);
    const Eigen::Vector3i v = grid.voxel_coords(voxel);
    int total = 0, hits = 0;
    for (int axis = 0; axis < 3; ++axis)
      for (int step = -1; step <= 1; step += 2) {
        Eigen::Vector3i w = v;
        w[axis] += step;
        if (w[axis] < 0 || w[axis] >= grid.dims[axis]) continue;
        ++total;
        hits += is_good(good, grid.cell_id(grid.voxel_index(w), o));
      }
    for (const int p : near[std::size_t(o)]) {
      ++total;
      hits += is_good(good, grid.cell_id(voxel, p));
    }
    sum += total > 0 ? double(hits) / total : 0.0;
  }
  return sum / double(good.size());
}

/// Mean epsilon_l1 (finite values) over the `top` best cells by grade (ties: lower cell id).
double epsilon_top(const GraspMap& map, int top) {
  std::vector<std::size_t> order(map.cells.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const std::size_t count = std::min(order.size(), std::size_t(top));
  std::partial_sort(order.begin(), order.begin() + std::ptrdiff_t(count), order.end(),
                    [&](std::size_t a, std::size_t b) {
                      const double ga = map.cells[a].measures[kGrade], gb = map.cells[b].measures[kGrade];
                      return ga != gb ? ga > gb : map.cells[a].cell_id < map.cells[b].cell_id;
                    });
  double sum = 0;
  int used = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const double e = map.cells[order[i]].measures[kEpsilonL1];
    if (std::isfinite(e)) sum += e, ++used;
  }
  return used > 0 ? sum / used : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

void check(const DesignMetricParams& p) {
  if (!(p.grade >= 0 && p.grade <= 1)) refuse("grade", "within [0, 1]", p.grade);
  if (p.k < 1) refuse("k", ">= 1", p.k);
  if (p.top < 1) refuse("top", ">= 1", p.top);
  if (p.approach_bands < 1 || p.approach_bands > 1000)
    refuse("approach_bands", "within [1, 1000]", p.approach_bands);
  if (p.approach_sectors < 1 || p.approach_sectors > 1000)
    refuse("approach_sectors", "within [1, 1000]", p.approach_sectors);
  if (p.orientation_neighbours < 0 || p.orientation_neighbours > 64)
    refuse("orientation_neighbours", "within [0, 64]", p.orientation_neighbours);
}

int approach_bin(const Eigen::Vector3d& approach, int bands, int sectors) {
  const double z = std::clamp(approach.z(), -1.0, 1.0);
  const int band = std::clamp(int(std::floor((z + 1) / 2 * bands)), 0, bands - 1);
  const double phi = std::atan2(approach.y(), approach.x()) + std::numbers::pi;  // [0, 2 pi]
  const int sector = std::clamp(int(std::floor(phi / (2 * std::numbers::pi) * sectors)), 0, sectors - 1);
  return band * sectors + sector;
}

MapMetrics map_metrics(const GraspMap& map, const DesignMetricParams& params) {
  check(params);
  MapMetrics m;
  m.cells_collision_free = map.counts.cells_collision_free;
  m.cells_graspable = map.counts.cells_graspable;
  m.graspable_share =
      m.cells_collision_free > 0 ? double(m.cells_graspable) / double(m.cells_collision_free) : 0.0;
  std::vector<std::int64_t> good;
  std::vector<char> bins(std::size_t(params.approach_bands * params.approach_sectors), 0);
  for (const MapCell& c : map.cells) {
    m.best_grade = std::max(m.best_grade, c.measures[kGrade]);
    if (!(c.measures[kGrade] >= params.grade)) continue;
    good.push_back(c.cell_id);  // ascending: the cells are sorted by id
    bins[std::size_t(approach_bin(c.rotation * Eigen::Vector3d::UnitZ(), params.approach_bands,
                                  params.approach_sectors))] = 1;
  }
  m.good_cells = std::int64_t(good.size());
  m.covered = m.good_cells >= params.k;
  m.approach_coverage = double(std::count(bins.begin(), bins.end(), 1)) / double(bins.size());
  m.pose_tolerance = pose_tolerance(map, good, params.orientation_neighbours);
  m.epsilon_top = epsilon_top(map, params.top);
  return m;
}

DesignAggregate aggregate_metrics(const std::vector<MapMetrics>& maps, int failed) {
  DesignAggregate a;
  a.objects = int(maps.size());
  a.objects_failed = failed;
  const auto mean = [&](auto value) {
    double sum = 0;
    int used = 0;
    for (const MapMetrics& m : maps) {
      const double v = value(m);
      if (std::isfinite(v)) sum += v, ++used;
    }
    return used > 0 ? sum / used : std::numeric_limits<double>::quiet_NaN();
  };
  if (maps.empty()) return a;
  a.object_coverage = mean([](const MapMetrics& m) { return m.covered ? 1.0 : 0.0; });
  a.graspable_cells = mean([](const MapMetrics& m) { return double(m.cells_graspable); });
  a.graspable_share = mean([](const MapMetrics& m) { return m.graspable_share; });
  a.good_cells = mean([](const MapMetrics& m) { return double(m.good_cells); });
  a.approach_coverage = mean([](const MapMetrics& m) { return m.approach_coverage; });
  a.pose_tolerance = mean([](const MapMetrics& m) { return m.pose_tolerance; });
  a.epsilon_top = mean([](const MapMetrics& m) { return m.epsilon_top; });
  return a;
}

}  // namespace graspmap
