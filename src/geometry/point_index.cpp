#include "geometry/point_index.hpp"

#include <algorithm>

namespace graspmap {

PointIndex::PointIndex(const std::vector<Eigen::Vector3d>& points) : points_(points) {
  adaptor_.pts = &points_;
  tree_ = std::make_unique<Tree>(3, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree_->buildIndex();
}

void PointIndex::radius_search(const Eigen::Vector3d& q, double r, std::vector<int>& out,
                               Matches& matches) const {
  out.clear();
  if (points_.empty()) return;
  matches.clear();
  nanoflann::SearchParams params;
  params.sorted = false;
  tree_->radiusSearch(q.data(), r * r, matches, params);
  out.reserve(matches.size());
  for (const auto& m : matches) out.push_back(int(m.first));
  std::sort(out.begin(), out.end());
}

void PointIndex::knn(const Eigen::Vector3d& q, int k, std::vector<int>& out, std::vector<double>& d2) const {
  const std::size_t n = std::min<std::size_t>(std::size_t(std::max(k, 0)), points_.size());
  std::vector<std::size_t> idx(n);
  d2.assign(n, 0.0);
  const std::size_t found = n ? tree_->knnSearch(q.data(), n, idx.data(), d2.data()) : 0;
  out.resize(found);
  d2.resize(found);
  for (std::size_t i = 0; i < found; ++i) out[i] = int(idx[i]);
}

}  // namespace graspmap
