#pragma once
// Synthetic table scenes for the planner tests: a square table at z = 0 (world frame), a box
// standing on it and, optionally, a second box beside it as clutter, seen by a camera above.
#include <Eigen/Geometry>
#include <vector>

#include "analytic_shapes.hpp"
#include "graspmap/cloud.hpp"
#include "graspmap/gripper.hpp"
#include "graspmap/planner.hpp"

namespace graspmap::test {

inline const Eigen::Vector3d kObjectSize(0.05, 0.05, 0.10), kObjectCenter(0, 0, 0.05);
inline const Eigen::Vector3d kClutterSize(0.04, 0.04, 0.08), kClutterCenter(0.075, 0, 0.04);

/// Plan parameters for these scenes: a 1 cm grid and the aligned 88-orientation grid (top-down
/// and horizontal approaches exactly), without the wrench measures. The boxes' flat, exactly
/// opposed faces make the nearest-facet search for epsilon meet degenerate steps, so about a
/// third of the kept cells fall back to the whole 6-D hull (some 25 ms each, 90 % of a plan's
/// time); these tests are about the scene, and epsilon is checked in map_builder_test and
/// nearest_facet_test.
inline PlanParams quick_plan_params(int k = 50) {
  PlanParams p;
  p.map.resolution = 0.01;
  p.map.orientations = 88;
  p.map.measures.wrench = false;
  p.k = k;
  return p;
}

/// `cloud` with `more` appended (points and normals).
inline void append(Cloud& cloud, const Cloud& more) {
  cloud.points.insert(cloud.points.end(), more.points.begin(), more.points.end());
  cloud.normals.insert(cloud.normals.end(), more.normals.begin(), more.normals.end());
}

/// A box standing on z = 0: its surface without the bottom face.
inline Cloud standing_box(const Eigen::Vector3d& size, const Eigen::Vector3d& center, double step) {
  const Cloud box = box_cloud(size, step, center);
  Cloud out;
  for (std::size_t i = 0; i < box.points.size(); ++i)
    if (box.points[i].z() > 1e-9) out.points.push_back(box.points[i]), out.normals.push_back(box.normals[i]);
  return out;
}

/// The scene in the world frame: table (half side `half`, 5 mm grid), the object box, and the
/// clutter box when `clutter`.
inline Cloud table_scene_world(bool clutter, double half = 0.25) {
  Cloud scene;
  scene.source = "scene";
  for (double x = -half; x <= half + 1e-9; x += 0.005)
    for (double y = -half; y <= half + 1e-9; y += 0.005) {
      const Eigen::Vector3d p(x, y, 0);
      const auto under = [&](const Eigen::Vector3d& c, const Eigen::Vector3d& s) {
        return std::abs(x - c.x()) < 0.5 * s.x() && std::abs(y - c.y()) < 0.5 * s.y();
      };
      if (under(kObjectCenter, kObjectSize) || (clutter && under(kClutterCenter, kClutterSize))) continue;
      scene.points.push_back(p);
      scene.normals.emplace_back(0, 0, 1);
    }
  append(scene, standing_box(kObjectSize, kObjectCenter, 0.004));
  if (clutter) append(scene, standing_box(kClutterSize, kClutterCenter, 0.004));
  return scene;
}

/// A camera at `eye` looking at the origin, its y axis pointing down the image (world z down).
inline Eigen::Isometry3d camera_looking_at_origin(const Eigen::Vector3d& eye) {
  const Eigen::Vector3d z = (-eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  world_from_camera.linear() << x, z.cross(x), z;
  world_from_camera.translation() = eye;
  return world_from_camera;
}

/// The scene expressed in the camera frame of `world_from_camera`.
/// The camera of the planner tests' scenes: at (-0.3, -0.4, 0.5), looking at the origin.
inline const Eigen::Isometry3d& camera() {
  static const Eigen::Isometry3d pose = camera_looking_at_origin({-0.3, -0.4, 0.5});
  return pose;
}

inline Cloud in_camera_frame(const Cloud& world, const Eigen::Isometry3d& world_from_camera) {
  Cloud out = world;
  const Eigen::Isometry3d camera_from_world = world_from_camera.inverse();
  for (auto& p : out.points) p = camera_from_world * p;
  for (auto& n : out.normals) n = camera_from_world.linear() * n;
  return out;
}

/// World-frame corners of the palm and of each open pad at a wrist pose.
inline std::vector<Eigen::Vector3d> gripper_corners(const GripperModel& g,
                                                    const Eigen::Isometry3d& world_from_wrist) {
  std::vector<Eigen::Vector3d> out;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d s(c & 1 ? 0.5 : -0.5, c & 2 ? 0.5 : -0.5, c & 4 ? 0.5 : -0.5);
    out.push_back(world_from_wrist * (g.palm.center + g.palm.size.cwiseProduct(s)));
    for (const Finger& f : g.fingers) {
      const Eigen::Vector3d u = f.closing, w = Eigen::Vector3d::UnitZ(), v = w.cross(u);
      out.push_back(world_from_wrist * (f.pad_center + (s.x() + 0.5) * -f.pad_thickness * u +
                                        s.y() * f.pad_width * v + s.z() * f.pad_height * w));
    }
  }
  return out;
}

}  // namespace graspmap::test
