// The planner's parameters (field table, check) and the choice of grasps from the object's map:
// world-frame poses, the approach and width constraints, non-maximum suppression with
// finger-swapped twins counted once, and the hint when nothing is left.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "common/parameter_check.hpp"
#include "graspmap/error.hpp"
#include "graspmap/planner.hpp"
#include "graspmap/queries.hpp"
#include "graspmap/so3_grid.hpp"
#include "plan/selection.hpp"

namespace graspmap {

namespace {}  // namespace

const std::vector<ParamField<PlanParams>>& plan_param_fields() {
  using P = PlanParams;
  using R = ParamRange;
  static const std::vector<ParamField<P>> fields = {
      {"downsample", &P::downsample, R::NonNegative, "m",
       "Voxel-downsample the object and the obstacles to this spacing after segmentation (0 = every point)",
       1.0},
      {"min_table_points", &P::min_table_points, R::Positive, "",
       "Fewer points on the dominant plane: no table"},
      {"table_gap", &P::table_gap, R::NonNegative, "m",
       "A cluster stands on the table when its lowest point and a table point are this close to the plane "
       "and to it",
       1.0},
      {"approach_cone", &P::approach_cone, R::NonNegative, "rad",
       "Largest angle between a grasp's approach and the approach direction", std::numbers::pi},
      {"max_width", &P::max_width, R::Positive, "m",
       "Largest opening width: the distance between the pads at contact (inf = off)",
       std::numeric_limits<double>::max(), true},
      {"k", &P::k, R::Positive, "", "Grasps returned at most"},
      {"min_distance", &P::min_distance, R::NonNegative, "m",
       "Non-maximum suppression: TCP distance under which two grasps may be one", 10.0},
      {"min_angle", &P::min_angle, R::NonNegative, "rad",
       "Non-maximum suppression: orientation difference under which two grasps may be one", std::numbers::pi},
      {"retreat_distance", &P::retreat_distance, R::NonNegative, "m",
       "The retreat pose lies this far above the grasp, along the table normal", 10.0},
      {"unobserved_tolerance", &P::unobserved_tolerance, R::Positive, "m",
       "With avoid_unobserved: a point up to this far behind an observed surface is on it", 1.0},
      {"unobserved_margin", &P::unobserved_margin, R::NonNegative, "m",
       "With avoid_unobserved: the fingers may enter unobserved space this near the object's box", 1.0},
  };
  return fields;
}

void check(const PlanParams& p) {
  require_fields(p, plan_param_fields(), "PlanParams");
  check(p.map);
  ObjectInputParams scene;  // the segmentation and normal fields, checked where prepare_object checks them
  scene.segmentation = p.segmentation;
  scene.normals.k = p.normals.k;
  check(scene);
  if (p.pick && !p.pick->allFinite()) throw Error("PlanParams::pick: must be finite");
  if (p.viewpoint && !p.viewpoint->allFinite()) throw Error("PlanParams::viewpoint: must be finite");
  if (p.cluster && *p.cluster < 0)
    throw Error("PlanParams::cluster: must be >= 0, got " + std::to_string(*p.cluster));
  if (p.approach_direction && !(p.approach_direction->allFinite() && p.approach_direction->norm() > 0))
    throw Error("PlanParams::approach_direction: must be a finite non-zero vector");
  check(p.regions);
}

namespace {

PlannedGrasp make_grasp(const GripperModel& gripper, const PlanParams& params, const PlanResult& result,
                        const MapCell& cell) {
  PlannedGrasp g;
  g.cell = cell;
  g.score = cell.measures[kGrade];
  const Eigen::Isometry3d world_from_object(result.map.input_from_object);
  g.object_from_wrist = object_from_wrist(cell);
  g.world_from_wrist = world_from_object * g.object_from_wrist;
  g.camera_from_wrist = result.world_from_camera.inverse(Eigen::Isometry) * g.world_from_wrist;
  const std::vector<Eigen::Vector3d> pads = detail::pads_at_contact(gripper, cell);
  Eigen::Vector3d tcp = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& pad : pads) tcp += pad;
  g.opening_width = detail::opening_width(pads);
  g.tcp = g.world_from_wrist * (tcp / double(std::max<std::size_t>(pads.size(), 1)));
  g.approach = g.world_from_wrist.linear().col(2);
  g.closing = g.world_from_wrist.linear().col(0);
  g.world_from_pregrasp =
      g.world_from_wrist * Eigen::Translation3d(0, 0, -params.map.simulation.approach_clearance);
  g.world_from_retreat =
      Eigen::Translation3d(result.table.normal * params.retreat_distance) * g.world_from_wrist;
  return g;
}

/// Two opposed fingers that swap places when the wrist turns half a turn about its z: then a pose
/// and the pose turned so describe one grasp.
bool swappable_fingers(const GripperModel& gripper) {
  if (gripper.fingers.size() != 2) return false;
  const Finger& a = gripper.fingers[0];
  const Finger& b = gripper.fingers[1];
  const Eigen::Vector3d half_turn(-1, -1, 1);  // Rz(pi) on a vector
  const auto near = [](const Eigen::Vector3d& x, const Eigen::Vector3d& y) { return (x - y).norm() <= 1e-9; };
  return gripper.closing == Closing::Symmetric && near(a.pad_center.cwiseProduct(half_turn), b.pad_center) &&
         near(a.closing.normalized().cwiseProduct(half_turn), b.closing.normalized()) &&
         a.travel == b.travel && a.pad_width == b.pad_width && a.pad_height == b.pad_height &&
         a.pad_thickness == b.pad_thickness && a.length == b.length && a.link_width == b.link_width;
}

// The dominant reason the map has no grasp, as one line.
std::string map_hint(const GraspMap& map) {
  const OutcomeCounts& o = map.outcomes;
  if (map.counts.cells_evaluated == 0)
    return "no wrist pose puts two pads on the object's surface: it may be too small or too thin for "
           "this gripper, or the cluster is a fragment (try PlanParams::cluster or PlanParams::pick)";
  const std::int64_t rejected = o.rejected_support + o.rejected_friction_cone + o.rejected_centroid_distance +
                                o.rejected_push + o.rejected_friction_load;
  const std::pair<std::int64_t, const char*> reasons[] = {
      {o.collision_support,
       "most candidates hit the table: the object may be too low for the fingers; a shorter "
       "SimulationParams::approach_clearance or a smaller collision margin may help"},
      {o.collision_object,
       "most candidates collide with the object itself: it may be wider than the gripper opens"},
      {o.collision_obstacle,
       "most candidates collide with other clusters next to the object: it is cluttered; choose "
       "another one (PlanParams::cluster) or clear the scene"},
      {o.too_few_contacts,
       "the pads rarely both touch the object: it may be wider than the aperture or too thin"},
      {rejected,
       "the acceptance tests turn the touching grasps down (AcceptanceParams, docs/map-builder.md)"},
  };
  const auto* top = std::max_element(std::begin(reasons), std::end(reasons),
                                     [](const auto& a, const auto& b) { return a.first < b.first; });
  return top->second;
}

std::string plan_hint(const PlanResult& result) {
  const PlanCounts& c = result.counts;
  if (c.map_grasps == 0) return map_hint(result.map);
  if (c.unobserved > 0)  // the last test: every distinct grasp left failed it
    return "every grasp left reaches into space the camera did not see (PlanParams::avoid_unobserved): "
           "view the object from another side, or plan without avoid_unobserved";
  if (c.scene_collisions > c.outside_cone && c.scene_collisions > c.too_wide)
    return "every grasp of the placed map that meets the constraints collides with the table or other "
           "clusters: check the object's pose, or clear the scene";
  if (c.outside_cone >= c.too_wide)
    return "every grasp of the map approaches outside the approach cone: widen PlanParams::approach_cone "
           "or change PlanParams::approach_direction";
  return "every grasp of the map is wider than PlanParams::max_width";
}

}  // namespace

namespace detail {

std::vector<Eigen::Vector3d> pads_at_contact(const GripperModel& gripper, const MapCell& cell) {
  std::vector<Eigen::Vector3d> pads;
  for (std::size_t f = 0; f < gripper.fingers.size(); ++f) {
    const Finger& finger = gripper.fingers[f];
    const double travel = f < cell.finger_travel.size() ? double(cell.finger_travel[f]) : 0.0;
    pads.push_back(finger.pad_center + finger.closing.normalized() * travel);
  }
  return pads;
}

double opening_width(const std::vector<Eigen::Vector3d>& pads) {
  double width = 0;
  for (std::size_t a = 0; a < pads.size(); ++a)
    for (std::size_t b = a + 1; b < pads.size(); ++b) width = std::max(width, (pads[a] - pads[b]).norm());
  return width;
}

bool cone_limits(const std::optional<Eigen::Vector3d>& direction, double cone) {
  return direction.has_value() && cone < std::numbers::pi;
}

bool outside_cone(const Eigen::Vector3d& approach, const Eigen::Vector3d& direction, double cone,
                  double cos_cone) {
  const double d = approach.dot(direction);
  return d < cos_cone - 1e-12 || (d < cos_cone + 1e-12 && std::acos(std::clamp(d, -1.0, 1.0)) > cone);
}

namespace {

// The approach cone in the map's object frame, where the cells' approaches are.
struct ConeTest {
  bool on = false;
  double cone = std::numbers::pi, cos_cone = -1;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  ConeTest(const PlanParams& p, const PlanResult& result)
      : on(cone_limits(p.approach_direction, p.approach_cone)),
        cone(p.approach_cone),
        cos_cone(std::cos(p.approach_cone)) {
    if (on)
      axis =
          result.map.input_from_object.topLeftCorner<3, 3>().transpose() * p.approach_direction->normalized();
  }
  bool outside(const MapCell& cell, std::size_t i, const std::vector<Eigen::Vector3d>& approaches) const {
    if (!on) return false;
    const Eigen::Vector3d approach =
        approaches.empty() ? Eigen::Vector3d(cell.rotation.toRotationMatrix().col(2)) : approaches[i];
    return outside_cone(approach, axis, cone, cos_cone);
  }
};

}  // namespace

std::vector<const MapCell*> constrained_cells(const GripperModel& gripper, const PlanParams& p,
                                              const std::vector<const MapCell*>& best_first,
                                              const std::vector<Eigen::Vector3d>& approaches,
                                              const SceneTest& scene, const PlanResult& result) {
  const ConeTest cone(p, result);
  std::vector<const MapCell*> out;
  for (std::size_t i = 0; i < best_first.size(); ++i) {
    const MapCell& cell = *best_first[i];
    if (cone.outside(cell, i, approaches)) continue;
    if (scene && scene(cell) != CollisionCause::None) continue;
    if (p.max_width < std::numeric_limits<double>::infinity() &&
        opening_width(pads_at_contact(gripper, cell)) > p.max_width)
      continue;
    out.push_back(&cell);
  }
  return out;
}

void select_grasps(const GripperModel& gripper, const PlanParams& p,
                   const std::vector<const MapCell*>& best_first,
                   const std::vector<Eigen::Vector3d>& approaches, const SceneTest& scene, bool stop_at_k,
                   PlanResult& result) {
  result.grasps.clear();
  result.counts = PlanCounts{};
  result.counts.map_grasps = std::int64_t(best_first.size());
  const bool swappable = swappable_fingers(gripper);
  const Eigen::Matrix3d half_turn = Eigen::Vector3d(-1, -1, 1).asDiagonal();
  const ConeTest cone(p, result);
  const double twin_distance = std::max(p.min_distance, 1e-9), twin_angle = std::max(p.min_angle, 1e-6);
  for (std::size_t i = 0; i < best_first.size(); ++i) {
    const MapCell& cell = *best_first[i];
    if (cone.outside(cell, i, approaches)) {  // the approach alone, before the whole grasp
      ++result.counts.outside_cone;
      continue;
    }
    if (scene) {  // before the whole grasp is made: most cells of a placed map fail here
      const CollisionCause c = scene(cell);
      if (c != CollisionCause::None) {
        ++result.counts.scene_collisions;
        ++(c == CollisionCause::Support ? result.map.outcomes.collision_support
                                        : result.map.outcomes.collision_obstacle);
        continue;
      }
    }
    PlannedGrasp g = make_grasp(gripper, p, result, cell);
    if (g.opening_width > p.max_width) {
      ++result.counts.too_wide;
      continue;
    }
    bool duplicate = false, twin = false;
    const Eigen::Matrix3d r = g.world_from_wrist.linear();
    for (const PlannedGrasp& kept : result.grasps) {
      const double distance = (g.tcp - kept.tcp).norm();
      const Eigen::Matrix3d rk = kept.world_from_wrist.linear();
      if (distance < p.min_distance && rotation_angle(r, rk) < p.min_angle)
        duplicate = true;
      else if (swappable && distance <= twin_distance && rotation_angle(r, rk * half_turn) <= twin_angle)
        twin = true;
      if (duplicate || twin) break;
    }
    if (duplicate || twin) {
      ++(twin ? result.counts.twins : result.counts.suppressed);
      continue;
    }
    if (int(result.grasps.size()) >= p.k) {
      ++result.counts.beyond_k;
      continue;
    }
    // Last, as it samples the whole gripper: only distinct grasps that would be kept are tested.
    if (result.unobserved_space && result.unobserved_space->blocks(g.world_from_wrist, cell.finger_travel)) {
      ++result.counts.unobserved;
      continue;
    }
    result.grasps.push_back(std::move(g));
    if (stop_at_k && int(result.grasps.size()) >= p.k) {
      result.counts.not_examined = std::int64_t(best_first.size() - i - 1);
      break;
    }
  }
  result.hint = result.grasps.empty() ? plan_hint(result) : "";
}

}  // namespace detail

void Planner::select_grasps(PlanResult& result) const {
  // Best first: grade, then the smaller push (the more centred grasp), then the cell id.
  detail::select_grasps(gripper_, params_, best_cells(result.map, int(result.map.cells.size())), {}, {},
                        false, result);
}

}  // namespace graspmap
