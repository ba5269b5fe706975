#pragma once
// Centroid, covariance and principal axes of a point set. Private to the library.
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <vector>

namespace graspmap {

struct PointStats {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  /// Columns: unit principal axes by decreasing variance.
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d variances = Eigen::Vector3d::Zero();  ///< decreasing
};

/// Statistics of the points selected by `ids` (all points when `ids` is null).
inline PointStats point_stats(const std::vector<Eigen::Vector3d>& pts,
                              const std::vector<int>* ids = nullptr) {
  PointStats s;
  const std::size_t n = ids ? ids->size() : pts.size();
  if (n == 0) return s;
  const auto at = [&](std::size_t i) -> const Eigen::Vector3d& {
    return pts[ids ? std::size_t((*ids)[i]) : i];
  };
  for (std::size_t i = 0; i < n; ++i) s.centroid += at(i);
  s.centroid /= double(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d = at(i) - s.centroid;
    s.covariance += d * d.transpose();
  }
  s.covariance /= double(n);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(s.covariance);
  // Eigen sorts eigenvalues increasing: reverse to decreasing.
  for (int k = 0; k < 3; ++k) {
    s.axes.col(k) = eig.eigenvectors().col(2 - k);
    s.variances[k] = eig.eigenvalues()[2 - k];
  }
  return s;
}

}  // namespace graspmap
