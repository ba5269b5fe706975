#pragma once
// k-d tree over a fixed point set (nanoflann 1.4 API). Private to the library.
#include <nanoflann.hpp>

#include <Eigen/Core>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

namespace graspmap {

class PointIndex {
 public:
  explicit PointIndex(const std::vector<Eigen::Vector3d>& points);

  /// Indices of the points within distance r of q, in ascending index order (deterministic).
  void radius_search(const Eigen::Vector3d& q, double r, std::vector<int>& out) const;
  /// Same set in the tree's traversal order (deterministic for a given tree and query; no sort):
  /// for hot loops that do not care about the order.
  void radius_search_unordered(const Eigen::Vector3d& q, double r, std::vector<int>& out) const;
  /// The k nearest neighbours of q (nearest first); squared distances in d2.
  void knn(const Eigen::Vector3d& q, int k, std::vector<int>& out, std::vector<double>& d2) const;

  /// Calls visit(index) for each point within distance r of q, in traversal order, until it
  /// returns false. Returns false when a visit stopped the search.
  template <class Visitor>
  bool visit_radius(const Eigen::Vector3d& q, double r, Visitor&& visit) const {
    VisitorResultSet<std::remove_reference_t<Visitor>> results{r * r, visit};
    if (!points_.empty()) tree_->findNeighbors(results, q.data(), nanoflann::SearchParams());
    return !results.stopped;
  }

  std::size_t size() const { return points_.size(); }

 private:
  template <class Visitor>
  struct VisitorResultSet {  // nanoflann result-set interface
    double radius2;
    Visitor& visit;
    bool stopped = false;
    void init() {}
    std::size_t size() const { return 0; }
    bool full() const { return true; }
    double worstDist() const { return radius2; }
    bool addPoint(double d2, std::size_t index) {
      if (d2 < radius2 && !visit(int(index))) stopped = true;
      return !stopped;
    }
  };
  struct Adaptor {
    const std::vector<Eigen::Vector3d>* pts;
    std::size_t kdtree_get_point_count() const { return pts->size(); }
    double kdtree_get_pt(std::size_t i, std::size_t d) const { return (*pts)[i][int(d)]; }
    template <class B> bool kdtree_get_bbox(B&) const { return false; }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Adaptor>,
                                                   Adaptor, 3, std::size_t>;
  std::vector<Eigen::Vector3d> points_;
  Adaptor adaptor_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace graspmap
