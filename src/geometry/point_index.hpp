#pragma once
// k-d tree over a fixed point set (nanoflann 1.4 API). Private to the library.
#include <nanoflann.hpp>

#include <Eigen/Core>
#include <memory>
#include <utility>
#include <vector>

namespace graspmap {

class PointIndex {
 public:
  explicit PointIndex(const std::vector<Eigen::Vector3d>& points);

  /// nanoflann's (index, squared distance) matches: the caller's scratch, reused across calls.
  using Matches = std::vector<std::pair<std::size_t, double>>;

  /// Indices of the points within distance r of q, in ascending index order (deterministic).
  void radius_search(const Eigen::Vector3d& q, double r, std::vector<int>& out, Matches& scratch) const;
  /// The k nearest neighbours of q (nearest first); squared distances in d2.
  void knn(const Eigen::Vector3d& q, int k, std::vector<int>& out, std::vector<double>& d2) const;

  std::size_t size() const { return points_.size(); }

 private:
  struct Adaptor {
    const std::vector<Eigen::Vector3d>* pts;
    std::size_t kdtree_get_point_count() const { return pts->size(); }
    double kdtree_get_pt(std::size_t i, std::size_t d) const { return (*pts)[i][int(d)]; }
    template <class B>
    bool kdtree_get_bbox(B&) const {
      return false;
    }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Adaptor>, Adaptor, 3,
                                                   std::size_t>;
  std::vector<Eigen::Vector3d> points_;
  Adaptor adaptor_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace graspmap
