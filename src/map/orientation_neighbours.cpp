// Adjacency on the orientation grid (graspmap/so3_grid.hpp): neighbours within an angle (the pose
// regions) and the k nearest rotations (the design study's pose tolerance).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <utility>

#include "graspmap/error.hpp"
#include "graspmap/so3_grid.hpp"

namespace graspmap {

double rotation_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return 2 * std::acos(std::min(1.0, std::abs(a.dot(b))));
}

double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const double c = 0.5 * ((a.transpose() * b).trace() - 1);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

double orientation_spacing(int n) {
  if (!is_valid_orientation_count(n))
    throw Error("orientation count: must be one of " + valid_orientation_counts() + "; got " +
                std::to_string(n));
  int level = 0;
  for (std::int64_t hopf = 72 * 8; hopf <= n; hopf *= 8) ++level;
  return std::numbers::pi / (3.0 * double(1 << level));
}

double orientation_neighbour_angle(int n) { return 1.5 * orientation_spacing(n); }

std::vector<std::vector<int>> orientation_neighbours(int n) {
  const double limit = orientation_neighbour_angle(n);
  const std::vector<Eigen::Quaterniond> grid = orientation_grid(n);
  std::vector<std::vector<int>> out(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i)
    for (std::size_t j = 0; j < grid.size(); ++j)
      if (i != j && rotation_angle(grid[i], grid[j]) <= limit) out[i].push_back(int(j));
  return out;
}

std::vector<std::vector<int>> nearest_orientations(int orientation_count, int count) {
  const std::vector<Eigen::Quaterniond> rotations = orientation_grid(orientation_count);
  const int n = int(rotations.size());
  count = std::clamp(count, 0, n - 1);
  std::vector<std::vector<int>> out(static_cast<std::size_t>(n));
  std::vector<std::pair<double, int>> by_angle;
  for (int i = 0; i < n; ++i) {
    by_angle.clear();
    for (int j = 0; j < n; ++j)
      if (j != i)  // |q_i . q_j| is the cosine of half the geodesic angle: larger is nearer
        by_angle.emplace_back(-std::abs(rotations[std::size_t(i)].dot(rotations[std::size_t(j)])), j);
    std::partial_sort(by_angle.begin(), by_angle.begin() + count, by_angle.end());
    for (int k = 0; k < count; ++k) out[std::size_t(i)].push_back(by_angle[std::size_t(k)].second);
  }
  return out;
}

}  // namespace graspmap
