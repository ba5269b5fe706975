// segment_scene: RANSAC fit of the dominant plane, then Euclidean clustering of the points off it;
// segment_object keeps one cluster.
#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "common/messages.hpp"
#include "common/progress.hpp"
#include "geometry/point_index.hpp"
#include "geometry/point_stats.hpp"
#include "graspmap/preprocess.hpp"

namespace graspmap {
namespace {

struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0;  // normal . p + offset = 0
  double distance(const Eigen::Vector3d& p) const { return std::fabs(normal.dot(p) + offset); }
};

std::size_t count_inliers(const std::vector<Eigen::Vector3d>& pts, const Plane& plane, double tol) {
  std::size_t n = 0;
  for (const auto& p : pts) n += plane.distance(p) <= tol;
  return n;
}

/// The plane with most inliers among `iterations` random 3-point planes, refitted once to its
/// inliers by least squares. Deterministic for the seed. Reports iterations, every few million
/// point tests.
Plane ransac_plane(const std::vector<Eigen::Vector3d>& pts, const SegmentParams& params,
                   const ProgressFn& progress_fn) {
  detail::Progress progress(progress_fn, ProgressStage::Segmentation, params.plane_iterations);
  const int report_every =
      int(std::max<std::size_t>(1, (std::size_t(1) << 22) / std::max<std::size_t>(pts.size(), 1)));
  std::mt19937_64 rng(params.seed);
  const std::size_t n = pts.size();
  Plane best;
  std::size_t best_count = 0;
  for (int it = 0; it < params.plane_iterations; ++it) {
    if (it % report_every == 0) {
      progress.advance_to(it);
    }
    const std::size_t a = rng() % n, b = rng() % n, c = rng() % n;
    const Eigen::Vector3d normal = (pts[b] - pts[a]).cross(pts[c] - pts[a]);
    const double len = normal.norm();
    if (!(len > 1e-12)) continue;
    Plane plane{normal / len, 0};
    plane.offset = -plane.normal.dot(pts[a]);
    const std::size_t count = count_inliers(pts, plane, params.plane_distance);
    if (count > best_count) best_count = count, best = plane;
  }
  progress.finish();
  if (best_count < 3) return best;
  std::vector<int> inliers;
  for (std::size_t i = 0; i < n; ++i)
    if (best.distance(pts[i]) <= params.plane_distance) inliers.push_back(int(i));
  const PointStats s = point_stats(pts, &inliers);
  Plane refined{s.axes.col(2), 0};
  refined.offset = -refined.normal.dot(s.centroid);
  return count_inliers(pts, refined, params.plane_distance) >= best_count ? refined : best;
}

}  // namespace

SceneSegments segment_scene(const Cloud& scene, const SegmentParams& params, const ProgressFn& progress_fn) {
  const auto& pts = scene.points;
  if (pts.size() < 3) detail::fail(scene.source, "segmentation needs at least 3 points");
  if (!(params.plane_distance >= 0) || !(params.cluster_distance > 0))
    detail::fail(scene.source, "segmentation distances must be positive");
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (!pts[i].allFinite()) detail::fail(scene.source, "point " + std::to_string(i) + " is not finite");

  const Plane plane = ransac_plane(pts, params, progress_fn);
  SceneSegments out;
  out.plane = SupportPlane{plane.normal, plane.offset};
  std::vector<int> rest;  // ids of the points off the plane
  for (std::size_t i = 0; i < pts.size(); ++i)
    (plane.distance(pts[i]) > params.plane_distance ? rest : out.plane_points).push_back(int(i));
  std::vector<Eigen::Vector3d> rest_pts;
  rest_pts.reserve(rest.size());
  for (int i : rest) rest_pts.push_back(pts[std::size_t(i)]);

  // Euclidean clusters of the remaining points (flood fill over radius neighbourhoods), reported
  // by points labelled.
  detail::Progress progress(progress_fn, ProgressStage::Clustering, std::int64_t(rest_pts.size()));
  constexpr std::int64_t kReport = 1 << 14;
  std::int64_t labelled = 0;
  const PointIndex index(rest_pts);
  std::vector<int> label(rest_pts.size(), -1), stack, near;
  PointIndex::Matches matches;
  for (std::size_t s = 0; s < rest_pts.size(); ++s) {
    if (label[s] >= 0) continue;
    std::vector<int> cluster;
    label[s] = int(out.clusters_found);
    stack.assign(1, int(s));
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      cluster.push_back(rest[std::size_t(i)]);
      if (++labelled % kReport == 0) {
        progress.advance_to(labelled);
      }
      index.radius_search(rest_pts[std::size_t(i)], params.cluster_distance, near, matches);
      for (int j : near)
        if (label[std::size_t(j)] < 0) label[std::size_t(j)] = label[s], stack.push_back(j);
    }
    ++out.clusters_found;
    if (int(cluster.size()) < params.min_cluster_points) continue;
    std::sort(cluster.begin(), cluster.end());
    out.clusters.push_back(std::move(cluster));
  }
  progress.finish();
  return out;
}

Cloud subset(const Cloud& cloud, const std::vector<int>& ids) {
  Cloud out;
  out.viewpoint = cloud.viewpoint;
  out.from_mesh = cloud.from_mesh;
  out.source = cloud.source;
  const bool normals = cloud.normals.size() == cloud.points.size();
  out.points.reserve(ids.size());
  for (int i : ids) {
    out.points.push_back(cloud.points[std::size_t(i)]);
    if (normals) out.normals.push_back(cloud.normals[std::size_t(i)]);
  }
  return out;
}

Cloud segment_object(const Cloud& scene, const SegmentParams& params, SupportPlane* table,
                     const ProgressFn& progress) {
  const SceneSegments segments = segment_scene(scene, params, progress);
  const auto& pts = scene.points;
  int chosen = -1;
  double chosen_score = 0;
  for (int c = 0; c < int(segments.clusters.size()); ++c) {
    const auto& cl = segments.clusters[std::size_t(c)];
    double score = -double(cl.size());  // smaller is better
    if (params.pick) {
      score = INFINITY;
      for (int i : cl) score = std::min(score, (pts[std::size_t(i)] - *params.pick).norm());
    }
    if (chosen < 0 || score < chosen_score) chosen = c, chosen_score = score;
  }
  if (chosen < 0)
    detail::fail(scene.source, "segmentation found no cluster of at least " +
                                   std::to_string(params.min_cluster_points) + " points (" +
                                   std::to_string(segments.plane_points.size()) + " of " +
                                   std::to_string(pts.size()) + " points on the dominant plane; " +
                                   std::to_string(segments.clusters_found) + " clusters, all smaller)");

  const std::vector<int>& ids = segments.clusters[std::size_t(chosen)];
  Cloud out = subset(scene, ids);
  if (table) {
    double mean_height = 0;
    for (const auto& p : out.points) mean_height += segments.plane.height(p);
    const double sign = mean_height < 0 ? -1.0 : 1.0;  // the object is above its support
    *table = SupportPlane{sign * segments.plane.normal, sign * segments.plane.offset};
  }
  return out;
}

}  // namespace graspmap
