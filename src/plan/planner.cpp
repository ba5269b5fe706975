// Planner: the scene (world frame, table plane, clusters, the chosen object), the object's model
// with the table as its support and the other clusters as obstacles, and its map.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>

#include "common/messages.hpp"
#include "geometry/point_index.hpp"
#include "graspmap/error.hpp"
#include "graspmap/map_query.hpp"
#include "graspmap/planner.hpp"
#include "graspmap/queries.hpp"
#include "plan/selection.hpp"

namespace graspmap {

namespace detail {
// The scene in the world frame and what segmentation found in it.
struct Scene {
  Cloud cloud;  // world frame
  SceneSegments segments;
  PlanResult result;
};
}  // namespace detail

namespace {

using detail::Scene;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string vector_text(const Eigen::Vector3d& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f)", v.x(), v.y(), v.z());
  return buf;
}

Cloud to_world(const Cloud& scene, const Eigen::Isometry3d& world_from_camera,
               const std::optional<Eigen::Vector3d>& viewpoint) {
  Cloud out;
  out.source = scene.source;
  out.from_mesh = scene.from_mesh;
  out.points.reserve(scene.points.size());
  for (const auto& p : scene.points) out.points.push_back(world_from_camera * p);
  out.normals.reserve(scene.normals.size());
  for (const auto& n : scene.normals) out.normals.push_back(world_from_camera.linear() * n);
  out.viewpoint = world_from_camera * viewpoint.value_or(scene.viewpoint.value_or(Eigen::Vector3d::Zero()));
  return out;
}

// Position, size, height above the table and distance from the camera of each cluster; whether
// it stands on the table.
std::vector<SceneCluster> describe_clusters(const Cloud& cloud, const SceneSegments& segments,
                                            const SupportPlane& table, const Eigen::Vector3d& camera,
                                            double table_gap) {
  std::vector<Eigen::Vector3d> table_pts;
  table_pts.reserve(segments.plane_points.size());
  for (int i : segments.plane_points) table_pts.push_back(cloud.points[std::size_t(i)]);
  const PointIndex table_index(table_pts);
  std::vector<int> ids;
  std::vector<double> d2;
  std::vector<SceneCluster> out;
  for (std::size_t c = 0; c < segments.clusters.size(); ++c) {
    SceneCluster s;
    s.id = int(c);
    s.points = segments.clusters[c].size();
    Eigen::AlignedBox3d box;
    s.height = std::numeric_limits<double>::infinity();
    s.camera_distance = std::numeric_limits<double>::infinity();
    for (int i : segments.clusters[c]) {
      const Eigen::Vector3d& p = cloud.points[std::size_t(i)];
      s.centroid += p;
      box.extend(p);
      s.height = std::min(s.height, table.height(p));
      s.camera_distance = std::min(s.camera_distance, (p - camera).norm());
    }
    s.centroid /= double(s.points);
    s.extent = box.sizes();
    if (s.height >= -table_gap && s.height <= table_gap && !table_pts.empty()) {
      for (int i : segments.clusters[c]) {  // a table point beside the cluster's foot
        const Eigen::Vector3d& p = cloud.points[std::size_t(i)];
        if (table.height(p) > s.height + table_gap) continue;
        table_index.knn(p, 1, ids, d2);
        if (!d2.empty() && d2[0] <= table_gap * table_gap) {
          s.on_table = true;
          break;
        }
      }
    }
    out.push_back(s);
  }
  return out;
}

std::string clusters_text(const std::vector<SceneCluster>& clusters) {
  constexpr std::size_t kListed = 8;  // the rest as a count, so the message stays readable
  std::string text;
  for (const SceneCluster& c : clusters) {
    if (std::size_t(c.id) == kListed) {
      text += "; and " + std::to_string(clusters.size() - kListed) + " more";
      break;
    }
    text += (text.empty() ? "" : "; ") + std::to_string(c.id) + ": " + std::to_string(c.points) +
            " points at " + vector_text(c.centroid) + (c.on_table ? " on the table" : " off the table");
  }
  return text;
}

// The object's cluster by the parameters' rule; sets result.chosen and chosen_by.
void choose_cluster(const PlanParams& params, const Scene& scene, PlanResult& result) {
  const auto& clusters = result.clusters;
  const std::string& source = scene.cloud.source;
  if (params.cluster) {
    if (*params.cluster >= int(clusters.size()))
      detail::fail(source, "no cluster " + std::to_string(*params.cluster) + ": the scene has " +
                               std::to_string(clusters.size()) + " (ids 0 to " +
                               std::to_string(clusters.size() - 1) + ": " + clusters_text(clusters) + ")");
    result.chosen = *params.cluster;
    result.chosen_by = "cluster id";
    return;
  }
  double best = std::numeric_limits<double>::infinity();
  if (params.pick) {
    for (const SceneCluster& c : clusters)
      for (int i : scene.segments.clusters[std::size_t(c.id)]) {
        const double d = (scene.cloud.points[std::size_t(i)] - *params.pick).norm();
        if (d < best) best = d, result.chosen = c.id;
      }
    result.chosen_by = "pick";
    return;
  }
  for (const SceneCluster& c : clusters)
    if (c.on_table && c.camera_distance < best) best = c.camera_distance, result.chosen = c.id;
  if (result.chosen < 0)
    detail::fail(source, "no cluster stands on the table plane (within PlanParams::table_gap " +
                             std::to_string(params.table_gap) + " m): " + clusters_text(clusters) +
                             "; choose one with PlanParams::cluster or PlanParams::pick");
  result.chosen_by = "nearest the camera";
}

Scene analyse(const PlanParams& params, const Cloud& input, const Eigen::Isometry3d& world_from_camera,
              const ProgressFn& progress = {}) {
  check_rigid(world_from_camera, "world_from_camera");
  const auto t0 = Clock::now();
  Scene scene;
  scene.cloud = to_world(input, world_from_camera, params.viewpoint);
  PlanResult& result = scene.result;
  result.frame_id = params.frame_id;
  result.world_from_camera = world_from_camera;
  result.scene_points = scene.cloud.points.size();
  scene.segments = segment_scene(scene.cloud, params.segmentation, progress);
  const SceneSegments& segments = scene.segments;
  result.table_points = segments.plane_points.size();
  if (int(result.table_points) < params.min_table_points)
    detail::fail(input.source, "no table plane: the dominant plane holds " +
                                   std::to_string(result.table_points) + " of " +
                                   std::to_string(result.scene_points) + " points, fewer than " +
                                   "PlanParams::min_table_points " + std::to_string(params.min_table_points));
  const Eigen::Vector3d camera = world_from_camera.translation();
  result.table = segments.plane;
  if (result.table.height(camera) < 0)  // the camera looks at the table from above
    result.table = SupportPlane{-result.table.normal, -result.table.offset};
  if (segments.clusters.empty())
    detail::fail(input.source, "no cluster off the table plane: " + std::to_string(segments.clusters_found) +
                                   " found, all under SegmentParams::min_cluster_points " +
                                   std::to_string(params.segmentation.min_cluster_points) + " points");
  result.clusters = describe_clusters(scene.cloud, segments, result.table, camera, params.table_gap);
  choose_cluster(params, scene, result);
  result.timings["segmentation"] = seconds_since(t0);
  return scene;
}

// The other clusters' points that the gripper can reach from a pose around the object: within
// `box` (the object's bounds) grown by the gripper's reach and the approach corridor, downsampled.
std::vector<Eigen::Vector3d> nearby_obstacles(const Scene& scene, int object, Eigen::AlignedBox3d box,
                                              double reach, double spacing) {
  box.min().array() -= reach;
  box.max().array() += reach;
  Cloud out;
  for (std::size_t c = 0; c < scene.segments.clusters.size(); ++c) {
    if (int(c) == object) continue;
    for (int i : scene.segments.clusters[c])
      if (box.contains(scene.cloud.points[std::size_t(i)]))
        out.points.push_back(scene.cloud.points[std::size_t(i)]);
  }
  if (spacing > 0 && !out.points.empty()) out = downsample(out, spacing);
  return std::move(out.points);
}

// The scene's unobserved space for PlanParams::avoid_unobserved (null when off). The depth image's
// pixel is the scene's angular point spacing (median nearest-neighbour distance over range, from
// up to 512 of its points), scaled to its median range as ObservationModel expects, and at least
// PlanParams::downsample.
std::shared_ptr<const UnobservedSpace> unobserved_space(const PlanParams& params, const GripperModel& gripper,
                                                        const Scene& scene, int object) {
  if (!params.avoid_unobserved) return nullptr;
  const std::vector<Eigen::Vector3d>& pts = scene.cloud.points;
  const Eigen::Vector3d& camera = *scene.cloud.viewpoint;
  Eigen::AlignedBox3d box;
  for (int i : scene.segments.clusters[std::size_t(object)]) box.extend(pts[std::size_t(i)]);
  const PointIndex index(pts);
  std::vector<double> angles;
  std::vector<int> ids;
  std::vector<double> d2;
  const std::size_t stride = std::max<std::size_t>(1, pts.size() / 512);
  for (std::size_t k = 0; k < pts.size(); k += stride) {
    index.knn(pts[k], 2, ids, d2);
    const double range = (pts[k] - camera).norm();
    if (d2.size() == 2 && d2[1] > 0 && range > 0) angles.push_back(std::sqrt(d2[1]) / range);
  }
  std::vector<double> ranges;
  ranges.reserve(pts.size());
  for (const Eigen::Vector3d& p : pts) ranges.push_back((p - camera).norm());
  const auto median = [](std::vector<double>& v) {
    if (v.empty()) return 0.0;
    const auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
  };
  // Merged or duplicated points make nearest neighbours closer than the pixels: the spacing is at
  // least the planner's working resolution (downsample, else 3 mm).
  const double floor = params.downsample > 0 ? params.downsample : 0.003;
  const double angle = median(angles), spacing = std::max(floor, angle * median(ranges));
  return std::make_shared<const UnobservedSpace>(pts, camera, spacing, params.unobserved_tolerance, box,
                                                 params.unobserved_margin, gripper,
                                                 params.map.simulation.approach_clearance);
}

}  // namespace

void check_rigid(const Eigen::Isometry3d& pose, const std::string& what) {
  const Eigen::Matrix4d& m = pose.matrix();
  if (!m.allFinite()) throw Error(what + ": must be finite");
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  const double orthonormal = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthonormal > 1e-6 || std::abs(r.determinant() - 1) > 1e-6 ||
      (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6)
    throw Error(what + ": not a rigid transform (its rotation part must be orthonormal with determinant +1)");
}

Planner::Planner(GripperModel gripper, PlanParams params)
    : gripper_(std::move(gripper)), params_(std::move(params)) {
  check(params_);
}

double Planner::reach() const {
  return gripper_.reach() + params_.map.simulation.approach_clearance +
         std::max(0.0, params_.map.simulation.collision_margin);
}

PlanResult Planner::plan_with_map(const Cloud& input, const Eigen::Isometry3d& world_from_camera,
                                  const GraspMap& map, const Eigen::Isometry3d& world_from_model) const {
  const auto t_start = Clock::now();
  check_rigid(world_from_model, "world_from_model");
  const Eigen::Isometry3d world_from_object = world_from_model * Eigen::Isometry3d(map.input_from_object);
  PlanParams params = params_;  // the object: the cluster nearest the placed map, unless chosen
  const bool placed = !params.cluster && !params.pick;
  if (placed) params.pick = world_from_object.translation();
  Scene scene = analyse(params, input, world_from_camera);
  PlanResult& result = scene.result;
  if (placed) result.chosen_by = "object pose";
  const Eigen::Vector3d centre = world_from_object.translation();
  const Eigen::AlignedBox3d bounds(centre.array() - map.object_radius, centre.array() + map.object_radius);
  const std::vector<Eigen::Vector3d> obstacles =
      nearby_obstacles(scene, result.chosen, bounds, reach(), params_.downsample);
  result.obstacle_points = obstacles.size();
  result.unobserved_space = unobserved_space(params_, gripper_, scene, result.chosen);
  const MapQuery query(map, gripper_, params_);
  query.query(world_from_object, result.table, obstacles, result);
  result.map.input_file = map.input_file;
  result.timings["total"] = seconds_since(t_start);
  return result;
}

PlanResult Planner::segment(const Cloud& scene, const Eigen::Isometry3d& world_from_camera) const {
  return analyse(params_, scene, world_from_camera).result;
}

PlanResult Planner::plan(const Cloud& input, const Eigen::Isometry3d& world_from_camera,
                         const ProgressFn& progress, const WarningFn& warning) const {
  const auto t_start = Clock::now();
  const Scene scene = analyse(params_, input, world_from_camera, progress);
  PlanResult result = scene.result;
  plan_object(scene, result, progress, warning);
  result.timings["total"] = seconds_since(t_start);
  return result;
}

std::vector<PlanResult> Planner::plan_all(const Cloud& input, const Eigen::Isometry3d& world_from_camera,
                                          const ProgressFn& progress, const WarningFn& warning) const {
  const Scene scene = analyse(params_, input, world_from_camera, progress);
  std::vector<PlanResult> results;
  for (const SceneCluster& c : scene.result.clusters) {
    if (!c.on_table) continue;
    const auto t0 = Clock::now();
    PlanResult result = scene.result;
    result.chosen = c.id;
    result.chosen_by = "every cluster on the table";
    try {
      plan_object(scene, result, progress, warning);
    } catch (const Cancelled&) {
      throw;
    } catch (const Error& e) {  // this cluster cannot be planned (too small, too flat): say so, go on
      result.grasps.clear();
      result.hint = e.what();
    }
    result.timings["total"] = scene.result.timings.at("segmentation") + seconds_since(t0);
    results.push_back(std::move(result));
  }
  return results;
}

void Planner::plan_object(const Scene& scene, PlanResult& result, const ProgressFn& progress,
                          const WarningFn& warning) const {
  const auto t0 = Clock::now();
  // Segmentation saw every point (RANSAC counts pixels, so the table in front of the camera
  // outweighs a farther plane); the object and the obstacles are thinned for the map.
  Cloud object_cloud = subset(scene.cloud, scene.segments.clusters[std::size_t(result.chosen)]);
  if (params_.downsample > 0) object_cloud = downsample(object_cloud, params_.downsample);
  ObjectInputParams object_params;
  object_params.recompute_normals = params_.recompute_normals;
  object_params.normals = params_.normals;
  object_params.normals.viewpoint.reset();  // the cloud's (world-frame) viewpoint orients them
  object_params.support.mode = SupportMode::Plane;
  object_params.support.plane << result.table.normal, result.table.offset;
  Eigen::AlignedBox3d bounds;
  for (const auto& p : object_cloud.points) bounds.extend(p);
  object_params.object.obstacles =
      nearby_obstacles(scene, result.chosen, bounds, reach(), params_.downsample);
  result.obstacle_points = object_params.object.obstacles.size();
  result.object =
      std::make_shared<const ObjectModel>(prepare_object(object_cloud, object_params, progress, warning));
  result.timings["object"] = seconds_since(t0);
  const auto t1 = Clock::now();
  result.map = build_map(*result.object, gripper_, params_.map, progress);
  result.map.input_file = scene.cloud.source;
  result.timings["map"] = seconds_since(t1);
  const auto t2 = Clock::now();
  result.unobserved_space = unobserved_space(params_, gripper_, scene, result.chosen);
  select_grasps(result);
  result.timings["selection"] = seconds_since(t2);
  if (params_.regions.enabled) find_regions(result);
}

std::shared_ptr<const PoseEvaluator> Planner::pose_evaluator(const PlanResult& result) const {
  if (!result.object)
    throw Error(
        "PlanResult: no object model to grade poses against (a plan from a precomputed map has none)");
  return std::make_shared<const PoseEvaluator>(result.object, gripper_, params_.map, result.map.grid,
                                               Eigen::Isometry3d(result.map.input_from_object),
                                               pose_constraints(params_));
}

void Planner::find_regions(PlanResult& result) const {
  const auto t0 = Clock::now();
  const std::vector<const MapCell*> cells = detail::constrained_cells(
      gripper_, params_, best_cells(result.map, int(result.map.cells.size())), {}, {}, result);
  detail::describe_regions(params_, cells, result.object ? pose_evaluator(result).get() : nullptr, result);
  result.timings["regions"] = seconds_since(t0);
}

}  // namespace graspmap
