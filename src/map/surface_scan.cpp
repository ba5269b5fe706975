// The surface scan: cells reached by putting finger pads on (subsampled) surface points.
// A cell is a candidate when at least two fingers (one for a one-finger gripper) have in their
// swept pad volume a surface sample whose inward normal lies within the normal cone of the
// finger's force direction: with fewer, the cell cannot hold the object (docs/map-builder.md).
// Candidates the simulation would find colliding are dropped first (lossless pruning).
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/parameter_check.hpp"
#include "common/progress.hpp"
#include "graspmap/map_builder.hpp"
#include "graspmap/preprocess.hpp"
#include "gripper/box_raster.hpp"
#include "gripper/gripper_geometry.hpp"
#include "map/surface_scan.hpp"

namespace graspmap {

namespace {

// 1 um: a thousand times RasterMode::Superset's slack.
constexpr double kCollisionShrink = 1e-6;

// Per-thread scratch of one orientation, reused: one bit per finger and voxel (grippers have at
// most 32 fingers), and per voxel the number of samples in the open gripper (after prefix_sum_z).
struct Scratch {
  std::vector<std::uint32_t> fingers;
  std::vector<std::int32_t> blocked;
};

// Samples 1.5 voxels apart, but no farther than half the smallest pad side, so that every pad
// position on the surface has a sample within the margin (docs/benchmarks.md: the spacing
// trades candidate time against recall).
double default_sample_spacing(const GridSpec& grid, const std::vector<FingerGeometry>& fingers) {
  double spacing = 1.5 * grid.resolution;
  for (const FingerGeometry& f : fingers) spacing = std::min(spacing, f.half_face.minCoeff());
  return spacing;
}

// Surface samples: object points thinned to `spacing`, with their outward normals.
Cloud surface_samples(const ObjectModel& object, double spacing) {
  Cloud cloud;
  cloud.points = object.points();
  cloud.normals = object.normals();
  return spacing > 0 ? downsample(cloud, spacing) : cloud;
}

// Voxels whose centre c puts the point into the box: lo <= M^T (base - c) <= hi, i.e. the box
// in the frame (rotation -M, origin base).
template <class Mark>
void rasterise_box(const GridSpec& grid, const Eigen::Matrix3d& M, const Eigen::Vector3d& base,
                   const LocalBox& box, const Mark& mark) {
  const GridFrame frame{grid.origin, grid.resolution, grid.dims};
  // voxel_index({x, y, z}) = (z dims.y + y) dims.x + x, without its overflow checks per voxel:
  // the grid's voxel count is checked.
  const std::int64_t layer = std::int64_t(grid.dims.x()) * grid.dims.y();
  rasterise_oriented_box(frame, -M, base, box, [&](int x, int y, int z0, int z1) {
    const std::int64_t column = std::int64_t(y) * grid.dims.x() + x;
    for (int z = z0; z <= z1; ++z) mark(z * layer + column);
  });
}

// Adds +1 at z0 and -1 past z1 of every column span the box covers: after prefix_sum_z, each
// voxel holds how many boxes cover it, at a cost per column instead of per voxel.
template <RasterMode mode>
void count_box(const GridSpec& grid, const Eigen::Matrix3d& M, const Eigen::Vector3d& base,
               const LocalBox& box, std::vector<std::int32_t>& counts) {
  const GridFrame frame{grid.origin, grid.resolution, grid.dims};
  const std::int64_t layer = std::int64_t(grid.dims.x()) * grid.dims.y();
  rasterise_oriented_box<mode>(frame, -M, base, box, [&](int x, int y, int z0, int z1) {
    const std::int64_t column = std::int64_t(y) * grid.dims.x() + x;
    ++counts[std::size_t(z0 * layer + column)];
    if (z1 + 1 < grid.dims.z()) --counts[std::size_t((z1 + 1) * layer + column)];
  });
}

void prefix_sum_z(const GridSpec& grid, std::vector<std::int32_t>& counts) {
  const std::size_t layer = std::size_t(grid.dims.x()) * std::size_t(grid.dims.y());
  for (std::size_t i = layer; i < counts.size(); ++i) counts[i] += counts[i - layer];
}

// Voxels where a sample lies inside a box of the open gripper (any_open_gripper_box without a
// corridor: the pads, links and palm, which the simulation's boxes, with or without a corridor,
// hold) grown by the point margin: each such voxel is a collision (`blocked` > 0). The boxes are
// rasterised in RasterMode::Superset on the box shrunk by kCollisionShrink first, so that every
// voxel found has its sample well inside the box grown by the margin (the rasteriser's rounding,
// and the simulation's, are orders of magnitude below it). The palm, which is large, takes the
// coarser palm samples. (The approach corridor's longer boxes would be exact too, but cost more
// to rasterise than evaluating the few collisions they add: docs/map-builder.md.)
void mark_collisions(const GridSpec& grid, const GripperGeometry& geometry, const Eigen::Matrix3d& rotation,
                     const Cloud& samples, const Cloud& palm_samples, double point_margin,
                     std::vector<std::int32_t>& blocked) {
  blocked.assign(std::size_t(grid.voxel_count()), 0);
  const double grow = point_margin - kCollisionShrink;
  any_open_gripper_box(geometry, 0.0, [&](int f, const LocalBox& body) {
    const LocalBox box = body.grown(grow);
    if ((box.hi.array() <= box.lo.array()).any()) return false;
    if (f < 0) {
      for (const Eigen::Vector3d& p : palm_samples.points)
        count_box<RasterMode::Superset>(grid, rotation, p, box, blocked);
      return false;
    }
    const FingerGeometry& finger = geometry.fingers[std::size_t(f)];
    const Eigen::Matrix3d object_from_local = rotation * finger.wrist_from_local.linear();
    const Eigen::Vector3d pad_center_object = rotation * finger.wrist_from_local.translation();
    for (const Eigen::Vector3d& p : samples.points)
      count_box<RasterMode::Superset>(grid, object_from_local, p - pad_center_object, box, blocked);
    return false;
  });
  prefix_sum_z(grid, blocked);
}

}  // namespace

std::vector<std::int64_t> surface_scan_cells(const CellEvaluator& evaluator, const SurfaceScanParams& params,
                                             int threads, const ProgressFn& progress) {
  return detail::surface_scan_cells(evaluator, params, threads, progress, detail::SurfacePruning::Lossless);
}

std::vector<std::int64_t> detail::surface_scan_cells(const CellEvaluator& evaluator,
                                                     const SurfaceScanParams& params, int threads,
                                                     const ProgressFn& progress_fn, SurfacePruning pruning,
                                                     std::int64_t* support_dropped) {
  require_fields(params, surface_scan_param_fields(), "SurfaceScanParams");
  const GridSpec& grid = evaluator.grid();
  // One unit per orientation scanned; reported before the surface samples are drawn.
  detail::Progress progress(progress_fn, ProgressStage::Candidates, grid.orientation_count);
  const GraspSimulator& simulator = evaluator.simulator();
  const auto& fingers = simulator.geometry().fingers;
  const double spacing =
      params.sample_spacing > 0 ? params.sample_spacing : default_sample_spacing(grid, fingers);
  const Cloud samples = surface_samples(simulator.object(), spacing);
  // The palm is large: a coarser subset of real points still finds most palm collisions, at a
  // ninth of the rasterisation cost.
  const Cloud palm_samples = downsample(samples, 3 * spacing);
  const double cos_cone = std::cos(params.normal_cone);
  const double margin = params.margin_factor * spacing;  // a skipped point is near a sample
  const double start = std::min(0.0, simulator.point_margin());
  const bool prune = pruning == SurfacePruning::Lossless;
  const int n_orient = grid.orientation_count;
  // Checked (GridSpec::voxel_count throws past int64); the mask is indexed by it.
  const std::int64_t voxels = grid.voxel_count();
  std::vector<std::vector<std::int64_t>> per_orientation(static_cast<std::size_t>(n_orient));
  std::vector<std::int64_t> dropped(static_cast<std::size_t>(n_orient), 0);  // for the support
  tbb::enumerable_thread_specific<Scratch> scratches;

  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(0, n_orient, [&](int o) {
      if (progress.cancelled()) return;
      Scratch& scratch = scratches.local();
      std::vector<std::uint32_t>& mask = scratch.fingers;
      mask.assign(std::size_t(voxels), 0u);
      const Eigen::Matrix3d rotation = evaluator.orientations()[std::size_t(o)].toRotationMatrix();
      for (std::size_t f = 0; f < fingers.size(); ++f) {
        const FingerGeometry& finger = fingers[f];
        const Eigen::Matrix3d object_from_local = rotation * finger.wrist_from_local.linear();
        const Eigen::Vector3d pad_center_object = rotation * finger.wrist_from_local.translation();
        const Eigen::Vector3d force = object_from_local.col(0);
        const LocalBox sweep{
            {start - margin, -finger.half_face.x() - margin, -finger.half_face.y() - margin},
            {finger.sweep_length + margin, finger.half_face.x() + margin, finger.half_face.y() + margin}};
        const std::uint32_t bit = 1u << f;
        for (std::size_t i = 0; i < samples.points.size(); ++i) {
          if (-samples.normals[i].dot(force) < cos_cone) continue;  // inward normal vs force
          rasterise_box(grid, object_from_local, samples.points[i] - pad_center_object, sweep,
                        [&](std::int64_t v) { mask[std::size_t(v)] |= bit; });
        }
      }
      // Lossless pruning: a sample (a real cloud point) inside the open gripper makes the pose a
      // collision, and so does the support plane, tested as the simulation tests it first.
      if (prune)
        mark_collisions(grid, simulator.geometry(), rotation, samples, palm_samples, simulator.point_margin(),
                        scratch.blocked);
      std::vector<std::int64_t>& cells = per_orientation[std::size_t(o)];
      Eigen::Isometry3d object_from_wrist = Eigen::Isometry3d::Identity();
      object_from_wrist.linear() = rotation;  // the evaluator's pose of the cell, bit for bit
      const bool one_finger = fingers.size() == 1;
      for (std::int64_t v = 0; v < voxels; ++v) {
        const std::uint32_t m = mask[std::size_t(v)];
        if (one_finger ? m == 0 : (m & (m - 1)) == 0) continue;  // fewer than two fingers marked it
        if (prune) {
          if (scratch.blocked[std::size_t(v)] > 0) continue;
          object_from_wrist.translation() = grid.voxel_center(v);
          if (simulator.open_gripper_meets_support(object_from_wrist)) {
            ++dropped[std::size_t(o)];
            continue;
          }
        }
        cells.push_back(grid.cell_id(v, o));
      }
      progress.add(1);
    });
  });
  progress.finish();

  if (support_dropped) *support_dropped = std::accumulate(dropped.begin(), dropped.end(), std::int64_t(0));
  std::vector<std::int64_t> cells;
  for (const auto& c : per_orientation) cells.insert(cells.end(), c.begin(), c.end());
  std::sort(cells.begin(), cells.end());
  return cells;
}

}  // namespace graspmap
