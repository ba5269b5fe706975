// Contact simulation of one wrist pose (docs/simulation.md).
#include <algorithm>
#include <cmath>
#include <limits>

#include "graspmap/grasp.hpp"
#include "gripper_geometry.hpp"
#include "point_index.hpp"

namespace graspmap {

int GraspResult::touching_fingers() const {
  return int(std::count_if(fingers.begin(), fingers.end(),
                           [](const FingerContact& f) { return f.touching; }));
}

GraspSimulator::GraspSimulator(const ObjectModel& object, const GripperModel& gripper,
                               const SimulationParams& params)
    : object_(object), gripper_(gripper), params_(params),
      geometry_(std::make_unique<GripperGeometry>(gripper)), reach_(geometry_->reach()) {}

GraspSimulator::~GraspSimulator() = default;

namespace {

// Maps object-frame points into a local frame given as local_from_object.
struct LocalMap {
  Eigen::Matrix3d rotation;
  Eigen::Vector3d origin;  // local origin in the object frame
  Eigen::Vector3d operator()(const Eigen::Vector3d& p) const { return rotation * (p - origin); }
};

LocalMap local_map(const Eigen::Isometry3d& object_from_wrist, const Eigen::Isometry3d& wrist_from_local) {
  const Eigen::Isometry3d object_from_local = object_from_wrist * wrist_from_local;
  return {object_from_local.linear().transpose(), object_from_local.translation()};
}

bool palm_collides(const ObjectModel& object, const Eigen::Isometry3d& object_from_wrist,
                   const LocalBox& palm, double clearance, std::vector<int>& neighbours) {
  object.index().radius_search(object_from_wrist * palm.center(), palm.half_diagonal(), neighbours);
  const LocalMap to_wrist = local_map(object_from_wrist, Eigen::Isometry3d::Identity());
  for (int i : neighbours)
    if (palm.contains(to_wrist(object.points()[i]), -clearance)) return true;
  return false;
}

// Sweeps one finger along its path: fills `contact` with its first contact and patch.
// Returns false when the open finger body collides with the cloud.
bool sweep_finger(const ObjectModel& object, const Eigen::Isometry3d& object_from_wrist,
                  const FingerGeometry& finger, const SimulationParams& params,
                  SimulationWorkspace& ws, FingerContact& contact) {
  const LocalBox query = finger.query_box(finger.sweep_length);
  object.index().radius_search(object_from_wrist * finger.to_wrist(query.center()),
                               query.half_diagonal(), ws.neighbours);
  const LocalMap to_local = local_map(object_from_wrist, finger.wrist_from_local);
  ws.depth.clear();
  double first = std::numeric_limits<double>::infinity();
  for (int i : ws.neighbours) {
    const Eigen::Vector3d p = to_local(object.points()[i]);
    if (finger.body_contains(p, -params.clearance)) return false;
    const bool swept = finger.in_sweep(p, -params.clearance, finger.sweep_length);
    if (swept) first = std::min(first, p.x());
    ws.depth.push_back(swept ? p.x() : std::numeric_limits<double>::infinity());
  }
  contact.patch.clear();
  contact.touching = std::isfinite(first);
  contact.travel = contact.touching ? std::max(0.0, first) : finger.travel;
  if (!contact.touching) return true;
  const double limit = first + params.compliance;
  for (std::size_t k = 0; k < ws.neighbours.size(); ++k)
    if (ws.depth[k] <= limit) contact.patch.push_back(ws.neighbours[k]);
  return true;
}

// Symmetric jaws advance together; the first to touch pushes the object along the closing
// axis until the other touches, so both end at the mean of their first-contact travels.
void centre_symmetric_jaws(double travel_limit, GraspResult& result) {
  FingerContact& a = result.fingers[0];
  FingerContact& b = result.fingers[1];
  if (a.touching && b.touching && 0.5 * (a.travel + b.travel) <= travel_limit) {
    result.centring_shift = 0.5 * std::abs(a.travel - b.travel);
    a.travel = b.travel = 0.5 * (a.travel + b.travel);
    return;
  }
  for (FingerContact* c : {&a, &b}) {
    if (c->touching && c->travel > travel_limit) {  // reachable only by pushing: did not happen
      c->touching = false;
      c->patch.clear();
      c->travel = travel_limit;
    }
  }
}

}  // namespace

void GraspSimulator::simulate(const Eigen::Isometry3d& object_from_wrist,
                              SimulationWorkspace& workspace, GraspResult& result) const {
  const GripperGeometry& geometry = *geometry_;
  result.fingers.resize(geometry.fingers.size());
  result.centring_shift = 0;
  result.status = GraspStatus::Collision;
  if (palm_collides(object_, object_from_wrist, geometry.palm, params_.clearance,
                    workspace.neighbours))
    return;
  for (std::size_t f = 0; f < geometry.fingers.size(); ++f)
    if (!sweep_finger(object_, object_from_wrist, geometry.fingers[f], params_, workspace,
                      result.fingers[f]))
      return;
  if (geometry.symmetric) centre_symmetric_jaws(geometry.fingers[0].travel, result);
  result.status =
      result.touching_fingers() >= 2 ? GraspStatus::Grasp : GraspStatus::TooFewContacts;
}

}  // namespace graspmap
