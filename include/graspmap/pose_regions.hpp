#pragma once
// Pose regions (docs/planning.md, "Pose regions"): the connected sets of a map's accepted cells,
// adjacent in position (6- or 26-connected voxels) and in orientation (neighbouring rotations of
// the SO(3) grid), each with its pose bounds, size and grades, and a seeded sampler of continuous
// wrist poses inside it: the goal region a sampling-based motion planner draws from.
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <vector>

#include "graspmap/grid.hpp"
#include "graspmap/map.hpp"
#include "graspmap/so3_grid.hpp"  // orientation_neighbours, the regions' orientation adjacency

namespace graspmap {

class PoseEvaluator;

struct RegionParams {
  bool enabled = false;    ///< Planner::plan computes the regions (PlanResult::regions)
  int connectivity = 26;   ///< voxel neighbours in position: 6 (faces) or 26 (faces, edges, corners)
  int samples = 100;       ///< continuous poses drawn from each region reported and graded (0 = none)
  std::uint64_t seed = 1;  ///< the samples' seed
  int max_regions = 10;    ///< regions reported, largest first (0 = all)
  /// Only cells of at least this grade form regions, and a sample counts as accepted only with at
  /// least this grade (0 = every accepted cell).
  double min_grade = 0;
};

/// Throws graspmap::Error "RegionParams::<field>: ..." for a connectivity other than 6 or 26, a
/// negative samples or max_regions, or a min_grade outside [0, 1].
void check(const RegionParams& params);

/// One region: a connected set of cells.
struct PoseRegion {
  int id = 0;  ///< rank: most cells first, then the best grade, then the smallest cell id
  std::vector<std::int64_t> cell_ids;  ///< its cells, ascending
  /// Object frame: the box of its cells' voxels (centres +- resolution / 2).
  Eigen::AlignedBox3d position_bounds;
  /// Object frame: the mean orientation of its cells (the principal eigenvector of the sum of
  /// q q^T; w >= 0) and the largest geodesic angle from it to a cell's rotation (rad).
  Eigen::Quaterniond central_rotation = Eigen::Quaterniond::Identity();
  double max_angle = 0;
  double best_grade = 0, mean_grade = 0;
  std::int64_t best_cell_id = -1;  ///< the best cell (ties: the smallest id)
  /// Samples drawn (RegionSampler) and graded by the pose evaluator; accepted ones and their mean grade.
  int samples = 0, samples_accepted = 0;
  double sample_mean_grade = std::numeric_limits<double>::quiet_NaN();
  double accepted_fraction() const {
    return samples > 0 ? double(samples_accepted) / samples : std::numeric_limits<double>::quiet_NaN();
  }
};

/// The connected sets of `members` (cells of `map`, any order; e.g. the cells left after a plan's
/// constraints): two cells are adjacent when their voxels are equal or neighbours (`connectivity`
/// 6 or 26) and their orientations are equal or neighbours (orientation_neighbours), and not both
/// equal. Every region, ranked (PoseRegion::id), without samples. Deterministic.
std::vector<PoseRegion> pose_regions(const GraspMap& map, const std::vector<const MapCell*>& members,
                                     int connectivity = 26);

/// Continuous wrist poses inside a region: a member cell chosen uniformly, the position uniform in
/// its voxel (centre +- resolution / 2 on each axis), the orientation its rotation turned by a
/// rotation uniform (Haar measure) in the ball of orientation_extent() = orientation_spacing / 2.
/// sample(i) depends only on the seed, the region's id and i: the same on every platform and for
/// any thread count.
class RegionSampler {
 public:
  RegionSampler(const PoseRegion& region, const GridSpec& grid, std::uint64_t seed);

  /// The i-th sample, object_from_wrist.
  Eigen::Isometry3d sample(std::uint64_t index) const;
  /// How far a pose (object frame) lies from the region's sampled extent: the smallest over its
  /// cells of the position's distance to the cell's voxel (m) plus metres_per_radian times the
  /// angle beyond orientation_extent() from the cell's rotation. 0 inside.
  double distance(const Eigen::Isometry3d& object_from_wrist, double metres_per_radian = 0.1) const;
  bool contains(const Eigen::Isometry3d& object_from_wrist) const { return distance(object_from_wrist) == 0; }

  double orientation_extent() const { return extent_; }
  std::size_t cells() const { return centres_.size(); }

 private:
  std::uint64_t seed_;
  double half_resolution_, extent_;
  std::vector<Eigen::Vector3d> centres_;
  std::vector<Eigen::Quaterniond> rotations_;
};

/// Draws `samples` poses from each region (RegionSampler with `seed`) and grades them with
/// `evaluator` (object frame; accepted = PoseGrade::accepted with a grade of at least min_grade),
/// in parallel on `threads` (0 = all): fills samples, samples_accepted and sample_mean_grade. The
/// same for any thread count.
void grade_region_samples(std::vector<PoseRegion>& regions, const GridSpec& grid,
                          const PoseEvaluator& evaluator, int samples, std::uint64_t seed, int threads,
                          double min_grade = 0);

}  // namespace graspmap
