// The 3D view's data (view_data.hpp): clouds, outline boxes from the gripper geometry, grasps.
#include "report/view_data.hpp"

#include <algorithm>
#include <cmath>

#include "graspmap/gripper_io.hpp"
#include "graspmap/queries.hpp"
#include "gripper/gripper_geometry.hpp"

namespace graspmap::report {

namespace {

/// Rounded to `step` (the view needs no more), so that the page stays small.
double rounded(double v, double step) { return std::round(v / step) * step; }

json vector_json(const Eigen::Vector3d& v, double step) {
  return json::array({rounded(v.x(), step), rounded(v.y(), step), rounded(v.z(), step)});
}

json box_json(int finger, const LocalBox& box, const Eigen::Isometry3d& wrist_from_local) {
  json frame = json::array();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) frame.push_back(wrist_from_local.linear()(r, c));
    frame.push_back(wrist_from_local.translation()(r));
  }
  return {{"finger", finger},
          {"lo", vector_json(box.lo, 1e-6)},
          {"hi", vector_json(box.hi, 1e-6)},
          {"wrist_from_local", frame}};
}

}  // namespace

std::vector<Eigen::Vector3d> thinned(const std::vector<Eigen::Vector3d>& points, std::size_t max_points) {
  if (max_points == 0) return {};
  const std::size_t stride = (points.size() + max_points - 1) / max_points;
  if (stride <= 1) return points;
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < points.size(); i += stride) out.push_back(points[i]);
  return out;
}

json cloud_json(const std::vector<Eigen::Vector3d>& points, const std::optional<SupportPlane>& plane) {
  json flat = json::array();
  double radius = 0;
  for (const Eigen::Vector3d& p : points) {
    for (int i = 0; i < 3; ++i) flat.push_back(rounded(p(i), 1e-5));
    radius = std::max(radius, p.norm());
  }
  json out = {{"points", flat}, {"radius", radius}, {"plane", nullptr}};
  if (plane) out["plane"] = {plane->normal.x(), plane->normal.y(), plane->normal.z(), plane->offset};
  return out;
}

json gripper_json(const GripperModel& gripper) {
  const GripperGeometry geometry(gripper);
  json boxes = json::array({box_json(-1, geometry.palm, Eigen::Isometry3d::Identity())});
  for (std::size_t f = 0; f < geometry.fingers.size(); ++f) {
    const FingerGeometry& finger = geometry.fingers[f];
    boxes.push_back(box_json(int(f), finger.pad, finger.wrist_from_local));
    if (finger.link.hi.z() > finger.link.lo.z())
      boxes.push_back(box_json(int(f), finger.link, finger.wrist_from_local));
  }
  return {{"name", gripper.name}, {"boxes", boxes}};
}

json grasps_json(const GraspMap& map, int top) {
  json out = json::array();
  for (const MapCell* cell : best_cells(map, top)) {
    const Eigen::Quaterniond q = cell->rotation.normalized();
    json travel = json::array();
    for (const float t : cell->finger_travel) travel.push_back(rounded(t, 1e-6));
    out.push_back({{"p", vector_json(cell->position, 1e-6)},
                   {"q", {q.w(), q.x(), q.y(), q.z()}},
                   {"travel", travel},
                   {"grade", cell->measures[kGrade]}});
  }
  return out;
}

GripperModel map_gripper(const GraspMap& map, const std::string& what) {
  return parse_gripper(map.gripper_yaml, what + " (its stored gripper '" + map.gripper_name + "')");
}

}  // namespace graspmap::report
