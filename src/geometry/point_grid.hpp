#pragma once
// A uniform grid over a fixed point set, for "which points lie in this oriented box" queries:
// the contact simulation's hot loop. Cheaper than k-d tree sphere queries for the long, thin
// boxes of finger sweeps, because only grid cells near the box are visited.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "gripper/box_raster.hpp"
#include "gripper/gripper_geometry.hpp"

namespace graspmap {

class PointGrid {
 public:
  /// Cell side chosen from the point spacing, bounded so the grid stays small.
  PointGrid(const std::vector<Eigen::Vector3d>& points, double spacing);

  /// Calls visit(index, local) for every point whose local coordinates
  /// local = rotation^T (p - origin) may lie in `box` (a superset: the visitor tests exactly),
  /// in a fixed order, until visit returns false. Returns false if a visit stopped it.
  template <class Visitor>
  bool visit_box(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& origin, const LocalBox& box,
                 Visitor&& visit) const {
    // A cell can hold box points only if its centre is within half a cell diagonal of the box.
    const double reach = 0.5 * std::sqrt(3.0) * cell_;
    const LocalBox grown{box.lo.array() - reach, box.hi.array() + reach};
    const Eigen::Matrix3d to_local = rotation.transpose();
    bool go_on = true;
    rasterise_oriented_box(frame_, rotation, origin, grown, [&](int x, int y, int z0, int z1) {
      for (int z = z0; z <= z1 && go_on; ++z) {
        const std::size_t cell = (std::size_t(z) * frame_.dims.y() + y) * frame_.dims.x() + x;
        for (std::uint32_t k = start_[cell]; k < start_[cell + 1] && go_on; ++k)
          go_on = visit(int(order_[k]), Eigen::Vector3d(to_local * (points_[order_[k]] - origin)));
      }
    });
    return go_on;
  }

 private:
  std::vector<Eigen::Vector3d> points_;
  double cell_ = 1;
  GridFrame frame_;
  std::vector<std::uint32_t> start_;  // CSR: points of cell c are order_[start_[c] .. start_[c+1])
  std::vector<std::uint32_t> order_;
};

}  // namespace graspmap
