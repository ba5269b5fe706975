#pragma once
// Rasterising an oriented box over a uniform grid: the cells whose centre c satisfies
// lo <= R^T (c - origin) <= hi, found column by column (for each x, y the three constraint
// rows bound c_z to an interval), so the cost follows the box's volume, not its bounding box's.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "gripper/gripper_geometry.hpp"

namespace graspmap {

/// A uniform grid: cell (i, j, k) has its centre at first_center + step * (i, j, k).
struct GridFrame {
  Eigen::Vector3d first_center;
  double step;
  Eigen::Vector3i dims;
};

/// How exact the cells found are. Exact: the cells whose centre lies in the box, each bound
/// divided out (the surface scan marks exactly these voxels). Superset: on the box grown by
/// `kSupersetSlack`, with each column's bounds as linear functions of the column's centre, their
/// coefficients precomputed per query, so that every cell Exact finds is found (and a few more on
/// the boundary) at a fraction of the cost: for queries whose caller tests each point exactly.
enum class RasterMode { Exact, Superset };
inline constexpr double kSupersetSlack = 1e-9;  ///< m, far above the rounding of either mode

namespace detail {

/// std::ceil and std::floor for |t| < 2^31, bit for bit, without their emulation on x86-64's
/// baseline (no SSE4.1 rounding instruction): a truncation and a compare.
inline int ceil_to_int(double t) {
  const int i = int(t);
  return i + (double(i) < t);
}
inline int floor_to_int(double t) {
  const int i = int(t);
  return i - (double(i) > t);
}

/// The grid cells holding the box's axis-aligned bounds: lo/hi (object frame) and the index
/// ranges vlo..vhi; false when they miss the grid.
inline bool box_bounds(const GridFrame& grid, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& origin,
                       const LocalBox& box, Eigen::Vector3d& lo, Eigen::Vector3d& hi, Eigen::Vector3i& vlo,
                       Eigen::Vector3i& vhi) {
  lo = Eigen::Vector3d::Constant(1e300);
  hi = Eigen::Vector3d::Constant(-1e300);
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d q((k & 1) ? box.hi.x() : box.lo.x(), (k & 2) ? box.hi.y() : box.lo.y(),
                            (k & 4) ? box.hi.z() : box.lo.z());
    const Eigen::Vector3d corner = origin + rotation * q;
    lo = lo.cwiseMin(corner);
    hi = hi.cwiseMax(corner);
  }
  for (int a = 0; a < 3; ++a) {
    vlo[a] = std::max(0, int(std::ceil((lo[a] - grid.first_center[a]) / grid.step)));
    vhi[a] = std::min(grid.dims[a] - 1, int(std::floor((hi[a] - grid.first_center[a]) / grid.step)));
    if (vlo[a] > vhi[a]) return false;
  }
  return true;
}

/// RasterMode::Superset for a rotation whose rows all have |r_z| >= 1e-12: row i bounds c_z to
/// [(L_i - a_i) / r_z, (H_i - a_i) / r_z] (L, H: the box's bounds, swapped when r_z < 0), with
/// a_i = r_x c_x + r_y c_y - r_i . origin, i.e. to P_i - S_i c_y - Q_i c_x, and so on.
template <class Span>
void rasterise_superset(const GridFrame& grid, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& origin,
                        const LocalBox& box, const Span& span) {
  Eigen::Vector3d lo, hi;
  Eigen::Vector3i vlo, vhi;
  if (!box_bounds(grid, rotation, origin, box, lo, hi, vlo, vhi)) return;
  double p_lo[3], p_hi[3], q[3], s[3];
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d r = rotation.col(i);
    const double inverse = 1.0 / r.z(), ro = r.dot(origin);
    const double first = inverse > 0 ? box.lo[i] : box.hi[i], last = inverse > 0 ? box.hi[i] : box.lo[i];
    p_lo[i] = (first + ro) * inverse;
    p_hi[i] = (last + ro) * inverse;
    q[i] = r.x() * inverse;
    s[i] = r.y() * inverse;
  }
  const double inverse_step = 1.0 / grid.step, fz = grid.first_center.z();
  for (int y = vlo.y(); y <= vhi.y(); ++y) {
    const double cy = grid.first_center.y() + grid.step * y;
    double row_lo[3], row_hi[3];
    for (int i = 0; i < 3; ++i) {
      row_lo[i] = p_lo[i] - s[i] * cy;
      row_hi[i] = p_hi[i] - s[i] * cy;
    }
    for (int x = vlo.x(); x <= vhi.x(); ++x) {
      const double cx = grid.first_center.x() + grid.step * x;
      const double zlo =
          std::max({lo.z(), row_lo[0] - q[0] * cx, row_lo[1] - q[1] * cx, row_lo[2] - q[2] * cx});
      const double zhi =
          std::min({hi.z(), row_hi[0] - q[0] * cx, row_hi[1] - q[1] * cx, row_hi[2] - q[2] * cx});
      if (zlo > zhi) continue;
      const int z0 = std::max(vlo.z(), ceil_to_int((zlo - fz) * inverse_step));
      const int z1 = std::min(vhi.z(), floor_to_int((zhi - fz) * inverse_step));
      if (z0 <= z1) span(x, y, z0, z1);
    }
  }
}

/// RasterMode::Exact, one column at a time. `divided` is the definition: each row's bounds on c_z
/// divided out, then the cell range, divided by the step. `cells` gives the same cells faster:
/// it multiplies by the reciprocals instead (a few ulps from the quotients), and takes that
/// result only when no bound lies within kTolerance of a cell centre (in steps; the products'
/// error is below 1e-12 steps for boxes within 1e3 m of the origin), so that the rounding cannot
/// change a cell; otherwise, and far from the origin, it calls `divided`.
class ExactColumns {
 public:
  ExactColumns(const GridFrame& grid, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& origin,
               const LocalBox& box, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
               const Eigen::Vector3i& vlo, const Eigen::Vector3i& vhi)
      : rotation_(rotation),
        ro_(rotation.transpose() * origin),
        box_(box),
        lo_z_(lo.z()),
        hi_z_(hi.z()),
        first_z_(grid.first_center.z()),
        step_(grid.step),
        inverse_step_(1.0 / grid.step),
        vlo_z_(vlo.z()),
        vhi_z_(vhi.z()) {
    for (int i = 0; i < 3; ++i) inverse_[i] = 1.0 / rotation.col(i).z();
    fast_ = std::max({std::abs(lo.z()), std::abs(hi.z()), std::abs(first_z_), origin.cwiseAbs().maxCoeff(),
                      box.lo.cwiseAbs().maxCoeff(), box.hi.cwiseAbs().maxCoeff()}) < 1e3;
  }

  /// The cells z0..z1 of column (cx, cy) whose centres lie in the box; false when there are none.
  bool cells(double cx, double cy, int& z0, int& z1) const {
    if (!fast_) return divided(cx, cy, z0, z1);
    double zlo = lo_z_, zhi = hi_z_;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d r = rotation_.col(i);
      const double a = r.x() * cx + r.y() * cy - ro_[i];
      if (std::abs(r.z()) < 1e-12) {
        if (a < box_.lo[i] || a > box_.hi[i]) return false;  // as `divided` decides it
        continue;
      }
      const double b0 = (box_.lo[i] - a) * inverse_[i], b1 = (box_.hi[i] - a) * inverse_[i];
      zlo = std::max(zlo, std::min(b0, b1));
      zhi = std::min(zhi, std::max(b0, b1));
    }
    if (zlo > zhi + kTolerance * step_) return false;
    const double tlo = (zlo - first_z_) * inverse_step_, thi = (zhi - first_z_) * inverse_step_;
    if (zlo < zhi - kTolerance * step_ && clear_of_centres(tlo) && clear_of_centres(thi)) {
      z0 = std::max(vlo_z_, ceil_to_int(tlo));
      z1 = std::min(vhi_z_, floor_to_int(thi));
      return z0 <= z1;
    }
    return divided(cx, cy, z0, z1);
  }

  /// The definition of the cells (the division form).
  bool divided(double cx, double cy, int& z0, int& z1) const {
    double zlo = lo_z_, zhi = hi_z_;
    // Row i of the constraint: q_i = r_i . (c - origin) = r_i . c - r_i . origin, r_i = column i.
    for (int i = 0; i < 3 && zlo <= zhi; ++i) {
      const Eigen::Vector3d r = rotation_.col(i);
      const double a = r.x() * cx + r.y() * cy - ro_[i];  // q_i = a + r_z c_z
      if (std::abs(r.z()) < 1e-12) {
        if (a < box_.lo[i] || a > box_.hi[i]) zhi = -1e300;
        continue;
      }
      double b0 = (box_.lo[i] - a) / r.z(), b1 = (box_.hi[i] - a) / r.z();
      if (b0 > b1) std::swap(b0, b1);
      zlo = std::max(zlo, b0);
      zhi = std::min(zhi, b1);
    }
    if (zlo > zhi) return false;
    z0 = std::max(vlo_z_, ceil_to_int((zlo - first_z_) / step_));
    z1 = std::min(vhi_z_, floor_to_int((zhi - first_z_) / step_));
    return z0 <= z1;
  }

 private:
  static constexpr double kTolerance = 1e-6;
  static bool clear_of_centres(double t) {
    if (!(std::abs(t) < 1e9)) return false;
    const double f = t - floor_to_int(t);
    return f > kTolerance && f < 1 - kTolerance;
  }

  Eigen::Matrix3d rotation_;
  Eigen::Vector3d ro_;
  LocalBox box_;
  double inverse_[3];
  double lo_z_, hi_z_, first_z_, step_, inverse_step_;
  int vlo_z_, vhi_z_;
  bool fast_ = false;
};

}  // namespace detail

/// Calls span(x, y, z0, z1) for every column x, y whose cells z0..z1 (inclusive, non-empty)
/// have their centres in the box, columns y outer and x inner.
template <RasterMode mode = RasterMode::Exact, class Span>
void rasterise_oriented_box(const GridFrame& grid, const Eigen::Matrix3d& rotation,
                            const Eigen::Vector3d& origin, const LocalBox& exact_box, const Span& span) {
  const LocalBox box = mode == RasterMode::Exact ? exact_box : exact_box.grown(kSupersetSlack);
  if (mode == RasterMode::Superset && (rotation.row(2).array().abs() >= 1e-12).all())
    return detail::rasterise_superset(grid, rotation, origin, box, span);
  Eigen::Vector3d lo, hi;
  Eigen::Vector3i vlo, vhi;
  if (!detail::box_bounds(grid, rotation, origin, box, lo, hi, vlo, vhi)) return;
  const detail::ExactColumns columns(grid, rotation, origin, box, lo, hi, vlo, vhi);
  for (int y = vlo.y(); y <= vhi.y(); ++y) {
    const double cy = grid.first_center.y() + grid.step * y;
    for (int x = vlo.x(); x <= vhi.x(); ++x) {
      int z0, z1;
      if (columns.cells(grid.first_center.x() + grid.step * x, cy, z0, z1)) span(x, y, z0, z1);
    }
  }
}

}  // namespace graspmap
