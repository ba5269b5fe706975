// Pose regions (include/graspmap/pose_regions.hpp): connected components of a map's cells over
// the grid's position and orientation neighbours, their bounds, and a counter-based sampler.
#include "graspmap/pose_regions.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "graspmap/error.hpp"
#include "graspmap/planner.hpp"
#include "graspmap/pose_evaluator.hpp"
#include "graspmap/so3_grid.hpp"
#include "plan/selection.hpp"

namespace graspmap {

namespace {

// Union-find with path halving; the smaller index becomes the root (deterministic).
struct Components {
  std::vector<std::size_t> parent;
  explicit Components(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t find(std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void join(std::size_t a, std::size_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// SplitMix64: the sampler's counter-based stream (the same on every platform).
std::uint64_t splitmix(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
double unit(std::uint64_t& state) { return double(splitmix(state) >> 11) * 0x1.0p-53; }  // [0, 1)

// The region's cells' voxel centres and rotations, the mean orientation and the grades.
void describe(const GraspMap& map, const std::vector<const MapCell*>& cells,
              const std::vector<Eigen::Quaterniond>& orientations, PoseRegion& r) {
  const GridSpec& g = map.grid;
  Eigen::Matrix4d scatter = Eigen::Matrix4d::Zero();
  double sum = 0;
  r.best_grade = -std::numeric_limits<double>::infinity();
  for (const MapCell* c : cells) {
    r.cell_ids.push_back(c->cell_id);
    const Eigen::Vector3d centre = g.voxel_center(c->cell_id / g.orientation_count);
    r.position_bounds.extend(Eigen::Vector3d(centre.array() - 0.5 * g.resolution));
    r.position_bounds.extend(Eigen::Vector3d(centre.array() + 0.5 * g.resolution));
    const Eigen::Vector4d q = orientations[std::size_t(c->cell_id % g.orientation_count)].coeffs();
    scatter += q * q.transpose();
    const double grade = c->measures[kGrade];
    sum += grade;
    if (grade > r.best_grade) r.best_grade = grade, r.best_cell_id = c->cell_id;
  }
  r.mean_grade = sum / double(cells.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> solver(scatter);
  Eigen::Vector4d mean = solver.eigenvectors().col(3);  // the largest eigenvalue's
  if (mean[3] < 0) mean = -mean;                        // coeffs() order: x, y, z, w
  r.central_rotation = Eigen::Quaterniond(mean[3], mean[0], mean[1], mean[2]).normalized();
  for (const MapCell* c : cells)
    r.max_angle = std::max(
        r.max_angle,
        rotation_angle(r.central_rotation, orientations[std::size_t(c->cell_id % g.orientation_count)]));
}

}  // namespace

void check(const RegionParams& p) {
  if (p.connectivity != 6 && p.connectivity != 26)
    throw Error("RegionParams::connectivity: must be 6 or 26, got " + std::to_string(p.connectivity));
  if (p.samples < 0) throw Error("RegionParams::samples: must be >= 0, got " + std::to_string(p.samples));
  if (p.max_regions < 0)
    throw Error("RegionParams::max_regions: must be >= 0, got " + std::to_string(p.max_regions));
  if (!(p.min_grade >= 0 && p.min_grade <= 1))
    throw Error("RegionParams::min_grade: must be within [0, 1], got " + std::to_string(p.min_grade));
}

std::vector<PoseRegion> pose_regions(const GraspMap& map, const std::vector<const MapCell*>& members,
                                     int connectivity) {
  RegionParams checked;
  checked.connectivity = connectivity;
  check(checked);
  const GridSpec& g = map.grid;
  const int n = g.orientation_count;
  std::vector<const MapCell*> cells = members;
  std::sort(cells.begin(), cells.end(),
            [](const MapCell* a, const MapCell* b) { return a->cell_id < b->cell_id; });
  cells.erase(std::unique(cells.begin(), cells.end(),
                          [](const MapCell* a, const MapCell* b) { return a->cell_id == b->cell_id; }),
              cells.end());
  std::vector<std::int64_t> ids(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) ids[i] = cells[i]->cell_id;
  // neighbour[o * n + o2]: o2 is o or one of its neighbours.
  std::vector<char> neighbour(std::size_t(n) * std::size_t(n), 0);
  const std::vector<std::vector<int>> adjacent = orientation_neighbours(n);
  for (int o = 0; o < n; ++o) {
    neighbour[std::size_t(o) * n + o] = 1;
    for (int o2 : adjacent[std::size_t(o)]) neighbour[std::size_t(o) * n + o2] = 1;
  }
  Components components(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::int64_t voxel = ids[i] / n;
    const int o = int(ids[i] % n);
    const Eigen::Vector3i v = g.voxel_coords(voxel);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int steps = std::abs(dx) + std::abs(dy) + std::abs(dz);
          if (connectivity == 6 && steps > 1) continue;
          const Eigen::Vector3i w = v + Eigen::Vector3i(dx, dy, dz);
          if ((w.array() < 0).any() || (w.array() >= g.dims.array()).any()) continue;
          const std::int64_t first = g.cell_id(g.voxel_index(w), 0);
          auto j = std::lower_bound(ids.begin(), ids.end(), first);
          for (; j != ids.end() && *j < first + n; ++j) {
            const int o2 = int(*j % n);
            if ((steps > 0 || o2 != o) && neighbour[std::size_t(o) * n + o2])
              components.join(i, std::size_t(j - ids.begin()));
          }
        }
  }
  std::vector<std::vector<const MapCell*>> groups;
  std::vector<std::size_t> group_of(cells.size(), std::size_t(-1));
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::size_t root = components.find(i);
    if (group_of[root] == std::size_t(-1)) group_of[root] = groups.size(), groups.emplace_back();
    groups[group_of[root]].push_back(cells[i]);
  }
  const std::vector<Eigen::Quaterniond> orientations = orientation_grid(n);
  std::vector<PoseRegion> regions(groups.size());
  for (std::size_t k = 0; k < groups.size(); ++k) describe(map, groups[k], orientations, regions[k]);
  std::stable_sort(regions.begin(), regions.end(), [](const PoseRegion& a, const PoseRegion& b) {
    if (a.cell_ids.size() != b.cell_ids.size()) return a.cell_ids.size() > b.cell_ids.size();
    if (a.best_grade != b.best_grade) return a.best_grade > b.best_grade;
    return a.cell_ids.front() < b.cell_ids.front();
  });
  for (std::size_t k = 0; k < regions.size(); ++k) regions[k].id = int(k);
  return regions;
}

RegionSampler::RegionSampler(const PoseRegion& region, const GridSpec& grid, std::uint64_t seed)
    : seed_(seed ^ (std::uint64_t(region.id) * 0xD1B54A32D192ED03ull)),
      half_resolution_(0.5 * grid.resolution),
      extent_(0.5 * orientation_spacing(grid.orientation_count)) {
  if (region.cell_ids.empty()) throw Error("RegionSampler: the region has no cells");
  const std::vector<Eigen::Quaterniond> orientations = orientation_grid(grid.orientation_count);
  for (std::int64_t id : region.cell_ids) {
    centres_.push_back(grid.voxel_center(id / grid.orientation_count));
    rotations_.push_back(orientations[std::size_t(id % grid.orientation_count)]);
  }
}

Eigen::Isometry3d RegionSampler::sample(std::uint64_t index) const {
  std::uint64_t state = seed_ ^ (index * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull);
  splitmix(state);
  const std::size_t cell = std::min(centres_.size() - 1, std::size_t(unit(state) * double(centres_.size())));
  Eigen::Vector3d offset;
  for (int a = 0; a < 3; ++a) offset[a] = (2 * unit(state) - 1) * half_resolution_;
  // A rotation uniform in the ball of radius extent_: axis uniform on the sphere, angle with the
  // Haar density sin^2(angle / 2), by rejection.
  const double z = 2 * unit(state) - 1, phi = 2 * std::numbers::pi * unit(state),
               s = std::sqrt(std::max(0.0, 1 - z * z));
  const Eigen::Vector3d axis(s * std::cos(phi), s * std::sin(phi), z);
  const double top = std::pow(std::sin(0.5 * extent_), 2);
  double angle = 0;
  for (int tries = 0; tries < 1000; ++tries) {
    angle = extent_ * unit(state);
    if (unit(state) * top <= std::pow(std::sin(0.5 * angle), 2)) break;
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() =
      (rotations_[cell] * Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis))).normalized().toRotationMatrix();
  pose.translation() = centres_[cell] + offset;
  return pose;
}

double RegionSampler::distance(const Eigen::Isometry3d& pose, double metres_per_radian) const {
  const Eigen::Quaterniond q(pose.linear());
  const Eigen::Vector3d p = pose.translation();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < centres_.size(); ++c) {
    const Eigen::Vector3d outside = ((p - centres_[c]).cwiseAbs().array() - half_resolution_).max(0.0);
    const double d =
        outside.norm() + metres_per_radian * std::max(0.0, rotation_angle(q, rotations_[c]) - extent_);
    best = std::min(best, d);
    if (best == 0) break;
  }
  return best;
}

void grade_region_samples(std::vector<PoseRegion>& regions, const GridSpec& grid,
                          const PoseEvaluator& evaluator, int samples, std::uint64_t seed, int threads,
                          double min_grade) {
  std::vector<RegionSampler> samplers;
  for (const PoseRegion& r : regions) samplers.emplace_back(r, grid, seed);
  const std::size_t total = regions.size() * std::size_t(std::max(samples, 0));
  std::vector<double> grades(total, 0);
  std::vector<char> accepted(total, 0);
  tbb::enumerable_thread_specific<EvaluationWorkspace> workspaces;
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(std::size_t(0), total, [&](std::size_t k) {
      const std::size_t r = k / std::size_t(samples);
      const PoseGrade g = evaluator.grade(samplers[r].sample(k % std::size_t(samples)), workspaces.local());
      if (g.accepted() && g.grade() >= min_grade) accepted[k] = 1, grades[k] = g.grade();
    });
  });
  for (std::size_t r = 0; r < regions.size(); ++r) {  // in index order: the same sums for any threads
    PoseRegion& region = regions[r];
    region.samples = samples;
    region.samples_accepted = 0;
    double sum = 0;
    for (int i = 0; i < samples; ++i) {
      const std::size_t k = r * std::size_t(samples) + std::size_t(i);
      if (!accepted[k]) continue;
      ++region.samples_accepted;
      sum += grades[k];
    }
    region.sample_mean_grade = region.samples_accepted > 0 ? sum / region.samples_accepted
                                                           : std::numeric_limits<double>::quiet_NaN();
  }
}

namespace detail {

void describe_regions(const PlanParams& params, const std::vector<const MapCell*>& cells,
                      const PoseEvaluator* evaluator, PlanResult& result) {
  PlanRegions out;
  out.params = params.regions;
  std::vector<const MapCell*> kept;
  for (const MapCell* c : cells)
    if (c->measures[kGrade] >= out.params.min_grade) kept.push_back(c);
  out.regions = pose_regions(result.map, kept, out.params.connectivity);
  out.found = out.regions.size();
  for (const PoseRegion& r : out.regions) out.cells += r.cell_ids.size();
  if (out.params.max_regions > 0 && out.regions.size() > std::size_t(out.params.max_regions))
    out.regions.resize(std::size_t(out.params.max_regions));
  out.graded = evaluator != nullptr;
  if (evaluator && out.params.samples > 0)
    grade_region_samples(out.regions, result.map.grid, *evaluator, out.params.samples, out.params.seed,
                         params.map.threads, out.params.min_grade);
  result.regions = std::move(out);
}

}  // namespace detail

}  // namespace graspmap
