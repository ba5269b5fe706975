// The surface scan: cells reached by putting a finger pad on a (subsampled) surface point.
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>

#include "graspmap/map_builder.hpp"
#include "graspmap/preprocess.hpp"
#include "gripper_geometry.hpp"

namespace graspmap {

namespace {

// Surface samples: object points thinned to `spacing`, with inward normals.
Cloud surface_samples(const ObjectModel& object, double spacing) {
  Cloud cloud;
  cloud.points = object.points();
  cloud.normals = object.normals();
  return spacing > 0 ? downsample(cloud, spacing) : cloud;
}

// Marks, for one orientation, every voxel whose centre puts surface point p inside finger
// `finger`'s swept pad volume (grown by `margin`).
void mark_voxels_for_point(const GridSpec& grid, const Eigen::Matrix3d& object_from_local,
                           const Eigen::Vector3d& pad_center_object, const LocalBox& sweep,
                           const Eigen::Vector3d& p, std::vector<bool>& voxels) {
  // Wrist positions c with  local(p) = object_from_local^T (p - c) - pad offset  in `sweep`:
  // c = p - pad_center_object - object_from_local * q, q in sweep.
  const Eigen::Vector3d base = p - pad_center_object;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d q((c & 1) ? sweep.hi.x() : sweep.lo.x(), (c & 2) ? sweep.hi.y() : sweep.lo.y(),
                            (c & 4) ? sweep.hi.z() : sweep.lo.z());
    const Eigen::Vector3d corner = base - object_from_local * q;
    lo = lo.cwiseMin(corner);
    hi = hi.cwiseMax(corner);
  }
  Eigen::Vector3i vlo, vhi;
  for (int a = 0; a < 3; ++a) {
    vlo[a] = std::max(0, int(std::ceil((lo[a] - grid.origin[a]) / grid.resolution)));
    vhi[a] = std::min(grid.dims[a] - 1, int(std::floor((hi[a] - grid.origin[a]) / grid.resolution)));
  }
  const Eigen::Matrix3d local_from_object = object_from_local.transpose();
  for (int z = vlo.z(); z <= vhi.z(); ++z)
    for (int y = vlo.y(); y <= vhi.y(); ++y)
      for (int x = vlo.x(); x <= vhi.x(); ++x) {
        const Eigen::Vector3i v(x, y, z);
        const Eigen::Vector3d center = grid.origin + grid.resolution * v.cast<double>();
        const Eigen::Vector3d q = local_from_object * (base - center);
        if (sweep.contains(q, 0.0)) voxels[std::size_t(grid.voxel_index(v))] = true;
      }
}

}  // namespace

std::vector<std::int64_t> surface_scan_cells(const CellEvaluator& evaluator,
                                             const SurfaceScanParams& params, int threads) {
  const GridSpec& grid = evaluator.grid();
  const GraspSimulator& simulator = evaluator.simulator();
  const double spacing = params.sample_spacing > 0 ? params.sample_spacing : grid.resolution;
  const Cloud samples = surface_samples(simulator.object(), spacing);
  const double cos_cone = std::cos(params.normal_cone);
  const double margin = spacing;  // a skipped point lies within about `spacing` of a sample
  const double clearance = simulator.params().clearance;
  const int n_orient = grid.orientation_count;
  std::vector<std::vector<bool>> marked(static_cast<std::size_t>(n_orient));

  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(0, n_orient, [&](int o) {
      std::vector<bool>& voxels = marked[std::size_t(o)];
      voxels.assign(std::size_t(grid.voxel_count()), false);
      const Eigen::Matrix3d rotation = evaluator.orientations()[std::size_t(o)].toRotationMatrix();
      for (const FingerGeometry& finger : simulator.geometry().fingers) {
        const Eigen::Matrix3d object_from_local = rotation * finger.wrist_from_local.linear();
        const Eigen::Vector3d pad_center_object = rotation * finger.wrist_from_local.translation();
        const Eigen::Vector3d force = object_from_local.col(0);
        LocalBox sweep;
        sweep.lo = {-clearance - margin, -finger.half_face.x() - margin, -finger.half_face.y() - margin};
        sweep.hi = {finger.sweep_length + margin, finger.half_face.x() + margin,
                    finger.half_face.y() + margin};
        for (std::size_t i = 0; i < samples.points.size(); ++i) {
          if (-samples.normals[i].dot(force) < cos_cone) continue;  // inward normal vs force
          mark_voxels_for_point(grid, object_from_local, pad_center_object, sweep,
                                samples.points[i], voxels);
        }
      }
    });
  });

  std::vector<std::int64_t> cells;
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v)
    for (int o = 0; o < n_orient; ++o)
      if (marked[std::size_t(o)][std::size_t(v)]) cells.push_back(grid.cell_id(v, o));
  return cells;
}

}  // namespace graspmap
