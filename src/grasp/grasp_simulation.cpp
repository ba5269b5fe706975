// Contact simulation of one wrist pose (docs/simulation.md).
#include <algorithm>
#include <cmath>
#include <limits>

#include "geometry/point_grid.hpp"
#include "grasp/scene_collision.hpp"
#include "graspmap/grasp.hpp"
#include "gripper/gripper_geometry.hpp"

namespace graspmap {

int GraspResult::touching_fingers() const {
  return int(
      std::count_if(fingers.begin(), fingers.end(), [](const FingerContact& f) { return f.touching; }));
}

GraspSimulator::GraspSimulator(const ObjectModel& object, const GripperModel& gripper,
                               const SimulationParams& params)
    : object_(object),
      gripper_(gripper),
      params_(params),
      geometry_(std::make_unique<GripperGeometry>(gripper)),
      reach_(geometry_->reach()),
      contact_band_(params.compliance + params.noise_band * object.noise()),
      point_margin_(params.collision_margin - params.noise_band * object.sensor_noise()),
      points_(std::make_unique<PointGrid>(object.points(), object.spacing())),
      scene_(std::make_unique<SceneCollision>(*geometry_, params, object.support(), object.obstacles(),
                                              object.spacing(), point_margin_)) {}

GraspSimulator::~GraspSimulator() = default;

namespace {

// Sweeps one finger along its path: fills `contact` with its first contact and patch. The path
// is searched in slabs about as long as the pad is wide, nearest first, and the search stops
// once the slabs beyond the first contact plus the compliance depth are reached.
void sweep_finger(const PointGrid& points, const Frame& frame, const FingerGeometry& finger,
                  double point_margin, double band, SimulationWorkspace& ws, FingerContact& contact) {
  const double start = std::min(0.0, point_margin), end = finger.sweep_length;
  const double segment = std::max(2 * finger.half_face.maxCoeff(), 1e-3);
  ws.depth.clear();
  contact.patch.clear();
  double first = std::numeric_limits<double>::infinity();
  const double *xs = points.xs(), *ys = points.ys(), *zs = points.zs();
  const std::uint32_t* index = points.index();
  const Eigen::Vector3d& o = frame.origin;
  const double half_width = finger.half_face.x(), half_height = finger.half_face.y();
  for (double x0 = start; x0 < end; x0 += segment) {
    if (x0 > first + band) break;
    const double x1 = std::min(end, x0 + segment);
    const LocalBox slab{{x0, -finger.half_face.x(), -finger.half_face.y()},
                        {x1, finger.half_face.x(), finger.half_face.y()}};
    // Half-open slabs (x0, x1]: each point belongs to exactly one slab; (x0, x1] lies in the
    // sweep's (start, end], so only the face's cross-section remains to be tested.
    ++ws.counts.queries;
    points.visit_runs(frame, slab, [&](std::uint32_t k0, std::uint32_t k1) {
      ws.counts.points += k1 - k0;
      for (std::uint32_t k = k0; k < k1; ++k) {
        const double dx = xs[k] - o.x(), dy = ys[k] - o.y(), dz = zs[k] - o.z();
        const double x = frame.x(dx, dy, dz);
        if (!(x > x0 && x <= x1)) continue;
        if (!(std::abs(frame.y(dx, dy, dz)) < half_width && std::abs(frame.z(dx, dy, dz)) < half_height))
          continue;
        first = std::min(first, x);
        ws.depth.push_back(x);
        contact.patch.push_back(int(index[k]));
      }
      return true;
    });
  }
  contact.touching = std::isfinite(first);
  contact.travel = contact.touching ? std::max(0.0, first) : finger.travel;
  // Keep the points within the contact band of the first contact, in the order found.
  const double limit = first + band;
  std::size_t kept = 0;
  for (std::size_t k = 0; k < contact.patch.size(); ++k)
    if (ws.depth[k] <= limit) contact.patch[kept++] = contact.patch[k];
  contact.patch.resize(kept);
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

CollisionCause GraspSimulator::open_gripper_collision(const Eigen::Isometry3d& object_from_wrist) const {
  QueryCounts counts;
  return open_gripper_collision(object_from_wrist, counts);
}

CollisionCause GraspSimulator::open_gripper_collision(const Eigen::Isometry3d& object_from_wrist,
                                                      QueryCounts& counts) const {
  // The support first: a few dot products per box, against point queries below.
  if (open_gripper_meets_support(object_from_wrist)) return CollisionCause::Support;
  if (open_gripper_holds_points(*points_, *geometry_, object_from_wrist, point_margin_,
                                params_.approach_clearance, counts))
    return CollisionCause::Object;
  if (scene_->open_gripper_meets_obstacles(object_from_wrist)) return CollisionCause::Obstacle;
  return CollisionCause::None;
}

bool GraspSimulator::open_gripper_meets_support(const Eigen::Isometry3d& object_from_wrist) const {
  return scene_->open_gripper_meets_support(object_from_wrist);
}

bool GraspSimulator::open_gripper_fits(const Eigen::Isometry3d& object_from_wrist) const {
  return open_gripper_collision(object_from_wrist) == CollisionCause::None;
}

void GraspSimulator::simulate(const Eigen::Isometry3d& object_from_wrist, SimulationWorkspace& workspace,
                              GraspResult& result) const {
  const GripperGeometry& geometry = *geometry_;
  result.fingers.resize(geometry.fingers.size());
  result.centring_shift = 0;
  result.status = GraspStatus::Collision;
  result.collision = open_gripper_collision(object_from_wrist, workspace.counts);
  if (result.collision != CollisionCause::None) return;
  for (std::size_t f = 0; f < geometry.fingers.size(); ++f) {
    const FingerGeometry& finger = geometry.fingers[f];
    sweep_finger(*points_, frame_of(object_from_wrist, finger.wrist_from_local), finger, point_margin_,
                 contact_band_, workspace, result.fingers[f]);
  }
  if (geometry.symmetric) centre_symmetric_jaws(geometry.fingers[0].travel, result);
  // Closing pads that would meet the support, or obstacle points, before their travel ends.
  for (std::size_t f = 0; f < geometry.fingers.size(); ++f) {
    result.collision = scene_->closing_pad(object_from_wrist, f, result.fingers[f].travel);
    if (result.collision != CollisionCause::None) return;
  }
  result.status = result.touching_fingers() >= 2 ? GraspStatus::Grasp : GraspStatus::TooFewContacts;
}

}  // namespace graspmap
