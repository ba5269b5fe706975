// The support plane and obstacle points a gripper must clear (src/grasp/scene_collision.hpp).
#include "grasp/scene_collision.hpp"

#include <algorithm>

#include "geometry/point_grid.hpp"
#include "gripper/gripper_geometry.hpp"

namespace graspmap {

namespace {

// The lowest height above `plane` of `box` (in the local frame `frame`) swept along the local
// displacement `sweep`: the box's centre height less its half sides projected on the normal,
// lowered by the sweep's descent.
double lowest_height(const SupportPlane& plane, const Frame& frame, const LocalBox& box,
                     const Eigen::Vector3d& sweep) {
  const Eigen::Vector3d n = frame.rotation.transpose() * plane.normal;
  const double centre = plane.height(frame.rotation * box.center() + frame.origin);
  return centre - (0.5 * (box.hi - box.lo)).cwiseProduct(n).cwiseAbs().sum() + std::min(0.0, sweep.dot(n));
}

}  // namespace

bool any_point_inside(const PointGrid& points, const Frame& frame, const LocalBox& box, double margin,
                      QueryCounts& counts) {
  ++counts.queries;
  const LocalBox query = box.grown(std::max(0.0, margin));
  const Eigen::Vector3d lo = box.lo.array() - margin, hi = box.hi.array() + margin;
  const double *xs = points.xs(), *ys = points.ys(), *zs = points.zs();
  const Eigen::Vector3d& o = frame.origin;
  // The coordinates are computed one at a time, each tested before the next is computed.
  return !points.visit_runs(frame, query, [&](std::uint32_t k0, std::uint32_t k1) {
    for (std::uint32_t k = k0; k < k1; ++k) {
      const double dx = xs[k] - o.x(), dy = ys[k] - o.y(), dz = zs[k] - o.z();
      const double x = frame.x(dx, dy, dz);
      if (!(x > lo.x() && x < hi.x())) continue;
      const double y = frame.y(dx, dy, dz);
      if (!(y > lo.y() && y < hi.y())) continue;
      const double z = frame.z(dx, dy, dz);
      if (z > lo.z() && z < hi.z()) {
        counts.points += k + 1 - k0;
        return false;
      }
    }
    counts.points += k1 - k0;
    return true;
  });
}

bool open_gripper_holds_points(const PointGrid& points, const GripperGeometry& geometry,
                               const Eigen::Isometry3d& object_from_wrist, double margin, double back,
                               QueryCounts& counts) {
  return any_open_gripper_box(geometry, back, [&](int f, const LocalBox& box) {
    const Eigen::Isometry3d wrist_from_local =
        f < 0 ? Eigen::Isometry3d::Identity() : geometry.fingers[std::size_t(f)].wrist_from_local;
    return any_point_inside(points, frame_of(object_from_wrist, wrist_from_local), box, margin, counts);
  });
}

SceneCollision::SceneCollision(const GripperGeometry& geometry, const SimulationParams& params,
                               std::optional<SupportPlane> support,
                               const std::vector<Eigen::Vector3d>& obstacles, double spacing,
                               double point_margin)
    : geometry_(&geometry),
      params_(params),
      point_margin_(point_margin),
      support_(std::move(support)),
      obstacles_(obstacles.empty() ? nullptr : std::make_unique<PointGrid>(obstacles, spacing)) {}

SceneCollision::~SceneCollision() = default;
SceneCollision::SceneCollision(SceneCollision&&) noexcept = default;

bool SceneCollision::open_gripper_meets_support(const Eigen::Isometry3d& object_from_wrist) const {
  if (!support_) return false;
  const double margin = params_.collision_margin;
  const Eigen::Vector3d corridor(0, 0, -params_.approach_clearance);  // wrist z = each finger's local z
  const Frame wrist = frame_of(object_from_wrist, Eigen::Isometry3d::Identity());
  if (lowest_height(*support_, wrist, geometry_->palm, corridor) <= margin) return true;
  for (const FingerGeometry& finger : geometry_->fingers)
    if (lowest_height(*support_, frame_of(object_from_wrist, finger.wrist_from_local), finger.body_box(),
                      corridor) <= margin)
      return true;
  return false;
}

bool SceneCollision::open_gripper_meets_obstacles(const Eigen::Isometry3d& object_from_wrist) const {
  QueryCounts counts;  // the obstacles' queries are not part of the object's evaluation counts
  return obstacles_ && open_gripper_holds_points(*obstacles_, *geometry_, object_from_wrist, point_margin_,
                                                 params_.approach_clearance, counts);
}

CollisionCause SceneCollision::closing_pad(const Eigen::Isometry3d& object_from_wrist, std::size_t f,
                                           double travel) const {
  const FingerGeometry& finger = geometry_->fingers[f];
  const Frame frame = frame_of(object_from_wrist, finger.wrist_from_local);
  if (support_ &&
      lowest_height(*support_, frame, finger.pad, Eigen::Vector3d(travel, 0, 0)) <= params_.collision_margin)
    return CollisionCause::Support;
  LocalBox swept = finger.pad;  // the pad from its open position to where it stops
  swept.hi.x() += travel;
  QueryCounts counts;
  if (obstacles_ && any_point_inside(*obstacles_, frame, swept, point_margin_, counts))
    return CollisionCause::Obstacle;
  return CollisionCause::None;
}

}  // namespace graspmap
