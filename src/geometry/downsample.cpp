// Voxel-grid downsampling: per occupied cube, the point nearest the cube's centroid.
#include <algorithm>
#include <array>
#include <cmath>

#include "common/messages.hpp"
#include "graspmap/preprocess.hpp"

namespace graspmap {

Cloud downsample(const Cloud& cloud, double spacing) {
  if (spacing == 0 || cloud.points.empty()) return cloud;
  if (!(spacing > 0) || !std::isfinite(spacing))
    detail::fail(cloud.source, "downsample spacing must be a positive number");
  const std::size_t n = cloud.points.size();
  std::vector<std::size_t> order;  // the finite points (others are dropped)
  order.reserve(n);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (std::size_t i = 0; i < n; ++i)
    if (cloud.points[i].allFinite()) {
      order.push_back(i);
      lo = lo.cwiseMin(cloud.points[i]);
      hi = hi.cwiseMax(cloud.points[i]);
    }
  if (order.empty()) detail::fail(cloud.source, "no finite points");
  if (((hi - lo) / spacing).maxCoeff() > 1e15)
    detail::fail(cloud.source, "downsample spacing is too small for the cloud's extent");

  std::vector<std::array<long long, 3>> cell(n);
  for (std::size_t i : order)
    for (int a = 0; a < 3; ++a)
      cell[i][std::size_t(a)] = (long long)std::floor((cloud.points[i][a] - lo[a]) / spacing);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return cell[a] != cell[b] ? cell[a] < cell[b] : a < b; });

  std::vector<std::size_t> keep;
  const std::size_t m = order.size();
  for (std::size_t begin = 0; begin < m;) {
    std::size_t end = begin;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    while (end < m && cell[order[end]] == cell[order[begin]]) centroid += cloud.points[order[end++]];
    centroid /= double(end - begin);
    std::size_t best = order[begin];
    double best_d2 = (cloud.points[best] - centroid).squaredNorm();
    for (std::size_t k = begin + 1; k < end; ++k) {
      const double d2 = (cloud.points[order[k]] - centroid).squaredNorm();
      if (d2 < best_d2) best = order[k], best_d2 = d2;  // ties: lowest index (sorted first)
    }
    keep.push_back(best);
    begin = end;
  }
  std::sort(keep.begin(), keep.end());  // input order

  Cloud out;
  out.viewpoint = cloud.viewpoint;
  out.from_mesh = cloud.from_mesh;
  out.source = cloud.source;
  const bool normals = cloud.normals.size() == n;
  out.points.reserve(keep.size());
  for (std::size_t i : keep) {
    out.points.push_back(cloud.points[i]);
    if (normals) out.normals.push_back(cloud.normals[i]);
  }
  return out;
}

}  // namespace graspmap
