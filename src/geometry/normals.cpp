// estimate_normals: k-NN PCA normals, oriented toward a viewpoint or, for a full model,
// outward by propagation over the k-NN graph (Hoppe et al. 1992: a minimum spanning tree on
// the cost 1 - |n_i . n_j|, so orientation flows along smooth surface first).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <queue>
#include <tuple>

#include "common/messages.hpp"
#include "common/progress.hpp"
#include "geometry/cloud_checks.hpp"
#include "geometry/point_index.hpp"
#include "geometry/point_stats.hpp"
#include "graspmap/preprocess.hpp"

namespace graspmap {
namespace {

/// Symmetric k-NN graph in compressed rows: neighbours of i are adj[start[i] .. start[i+1]).
struct Graph {
  std::vector<std::size_t> start;
  std::vector<int> adj;
};

Graph symmetric_graph(const std::vector<int>& knn, std::size_t n, std::size_t k) {
  Graph g;
  std::vector<std::size_t> degree(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < k; ++j) {
      const int o = knn[i * k + j];
      if (o < 0 || std::size_t(o) == i) continue;
      ++degree[i];
      ++degree[std::size_t(o)];
    }
  g.start.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) g.start[i + 1] = g.start[i] + degree[i];
  g.adj.resize(g.start[n]);
  std::vector<std::size_t> fill(g.start.begin(), g.start.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < k; ++j) {
      const int o = knn[i * k + j];
      if (o < 0 || std::size_t(o) == i) continue;
      g.adj[fill[i]++] = o;
      g.adj[fill[std::size_t(o)]++] = int(i);
    }
  return g;
}

/// The connected components of the graph, each as point ids in increasing order.
std::vector<std::vector<int>> components(const Graph& g, std::size_t n) {
  std::vector<std::vector<int>> out;
  std::vector<char> seen(n, 0);
  std::vector<int> stack;
  for (std::size_t s = 0; s < n; ++s) {
    if (seen[s]) continue;
    std::vector<int> comp;
    stack.assign(1, int(s));
    seen[s] = 1;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      comp.push_back(i);
      for (std::size_t e = g.start[std::size_t(i)]; e < g.start[std::size_t(i) + 1]; ++e)
        if (!seen[std::size_t(g.adj[e])]) {
          seen[std::size_t(g.adj[e])] = 1;
          stack.push_back(g.adj[e]);
        }
    }
    std::sort(comp.begin(), comp.end());
    out.push_back(std::move(comp));
  }
  return out;
}

/// Orients one connected component outward: seeded at the extreme point along a principal
/// axis whose normal is most nearly along that axis (its outward side is certain), then
/// propagated over a minimum spanning tree; finally the whole component is flipped if the
/// flux sum(n . (p - c)) is negative (it is positive, 3 x volume, for a closed outward surface).
void orient_component(const std::vector<Eigen::Vector3d>& pts, std::vector<Eigen::Vector3d>& nrm,
                      const Graph& g, const std::vector<int>& comp, detail::Progress& progress) {
  constexpr std::int64_t kReport = 1 << 16;  // points oriented between progress reports
  std::int64_t unreported = 0;
  const PointStats stats = point_stats(pts, &comp);
  int seed = comp[0];
  Eigen::Vector3d seed_dir = Eigen::Vector3d::UnitX();
  double best_certainty = -1;
  for (int a = 0; a < 3; ++a)
    for (double sign : {1.0, -1.0}) {
      const Eigen::Vector3d dir = sign * stats.axes.col(a);
      int extreme = comp[0];
      double best = -INFINITY;
      for (int i : comp) {
        const double d = (pts[std::size_t(i)] - stats.centroid).dot(dir);
        if (d > best) best = d, extreme = i;
      }
      const double certainty = std::fabs(nrm[std::size_t(extreme)].dot(dir));
      if (certainty > best_certainty) best_certainty = certainty, seed = extreme, seed_dir = dir;
    }
  if (nrm[std::size_t(seed)].dot(seed_dir) < 0) nrm[std::size_t(seed)] = -nrm[std::size_t(seed)];

  using Item = std::tuple<double, int, int>;  // cost, point, parent
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  std::vector<char> done(pts.size(), 0);
  queue.emplace(0.0, seed, -1);
  while (!queue.empty()) {
    const auto [cost, i, parent] = queue.top();
    queue.pop();
    const std::size_t u = std::size_t(i);
    if (done[u]) continue;
    done[u] = 1;
    if (++unreported == kReport) {
      progress.add(unreported);
      progress.check();
      unreported = 0;
    }
    if (parent >= 0 && nrm[u].dot(nrm[std::size_t(parent)]) < 0) nrm[u] = -nrm[u];
    for (std::size_t e = g.start[u]; e < g.start[u + 1]; ++e) {
      const int j = g.adj[e];
      if (!done[std::size_t(j)]) queue.emplace(1.0 - std::fabs(nrm[u].dot(nrm[std::size_t(j)])), j, i);
    }
  }

  progress.add(unreported);
  double flux = 0;
  for (int i : comp) flux += nrm[std::size_t(i)].dot(pts[std::size_t(i)] - stats.centroid);
  if (flux < 0)
    for (int i : comp) nrm[std::size_t(i)] = -nrm[std::size_t(i)];
}

}  // namespace

void estimate_normals(Cloud& cloud, const NormalParams& params, const ProgressFn& progress_fn) {
  const auto& pts = cloud.points;
  const std::size_t n = pts.size();
  if (n < 3)
    detail::fail(cloud.source, "estimating normals needs at least 3 points, got " + std::to_string(n));
  if (params.k < 3)
    detail::fail(cloud.source, "normal estimation needs k >= 3 neighbours, got " + std::to_string(params.k));
  for (std::size_t i = 0; i < n; ++i)
    if (!pts[i].allFinite()) detail::fail(cloud.source, "point " + std::to_string(i) + " is not finite");
  std::optional<Eigen::Vector3d> viewpoint = params.viewpoint ? params.viewpoint : cloud.viewpoint;
  if (viewpoint && !viewpoint->allFinite()) detail::fail(cloud.source, "the viewpoint is not finite");
  // A viewpoint inside the points' hull cannot be a sensor's: orient outward (ObjectModel warns).
  if (viewpoint && inside_hull(pts, *viewpoint)) viewpoint.reset();
  const std::size_t k = std::min<std::size_t>(std::size_t(params.k), n);

  // Progress: one unit per point fitted, and (without a viewpoint) one per point oriented.
  detail::Progress progress(progress_fn, ProgressStage::Normals, std::int64_t(viewpoint ? n : 2 * n));
  const PointIndex index(pts);
  std::vector<int> knn(n * k, -1);
  std::vector<Eigen::Vector3d> nrm(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256), [&](const auto& range) {
    if (progress.cancelled()) return;
    std::vector<int> ids;
    std::vector<double> d2;
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      index.knn(pts[i], int(k), ids, d2);
      std::copy(ids.begin(), ids.end(), knn.begin() + std::ptrdiff_t(i * k));
      nrm[i] = point_stats(pts, &ids).axes.col(2);
    }
    progress.add(std::int64_t(range.size()));
  });
  progress.check();

  if (viewpoint) {
    for (std::size_t i = 0; i < n; ++i)
      if (nrm[i].dot(*viewpoint - pts[i]) < 0) nrm[i] = -nrm[i];
  } else {
    const Graph g = symmetric_graph(knn, n, k);
    for (const auto& comp : components(g, n)) orient_component(pts, nrm, g, comp, progress);
  }
  progress.finish();
  cloud.normals = std::move(nrm);
}

}  // namespace graspmap
