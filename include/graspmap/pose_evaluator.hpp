#pragma once
// The pose-level evaluator (docs/planning.md, "Grading any wrist pose"): grades a continuous
// wrist pose — not only a grid cell, e.g. a pose an IK solver adjusted — exactly as the map's cell
// evaluator does (simulation, measures, acceptance; with the scene's table and other clusters when
// the object model holds them), then under the plan's constraints (approach cone, opening width).
// Object frame, or the planner's world frame through world_from_object.
#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "graspmap/grasp.hpp"
#include "graspmap/gripper.hpp"
#include "graspmap/map_builder.hpp"
#include "graspmap/object_model.hpp"

namespace graspmap {

struct PlanParams;

/// The plan's constraints on a grasp, after the map's own tests.
struct PoseConstraints {
  /// World-frame direction the gripper moves along (wrist z), within approach_cone; none = any.
  std::optional<Eigen::Vector3d> approach_direction;
  double approach_cone = 3.14159265358979323846;               ///< rad; pi = off
  double max_width = std::numeric_limits<double>::infinity();  ///< largest opening width (m)
};

/// The constraints of a plan: its approach direction and cone and its max_width.
PoseConstraints pose_constraints(const PlanParams& params);

/// How a wrist pose fared: the map's outcome and, for a grasp, its measures; then the constraints.
struct PoseGrade {
  PoseOutcome outcome = PoseOutcome::Collision;       ///< the map's cell evaluator's outcome
  CollisionCause collision = CollisionCause::None;    ///< on Collision: with what (first found)
  AcceptanceTest failed_test = AcceptanceTest::None;  ///< on Rejected: the first acceptance test failed
  /// On Rejected and Graspable: measures (kGrade the grade; on Rejected no wrench measures, NaN),
  /// finger supports and travels, cell_id -1 and the pose (object frame). Otherwise empty.
  MapCell cell;
  /// On Rejected and Graspable: the largest distance between two pad face centres at contact (m).
  double opening_width = std::numeric_limits<double>::quiet_NaN();
  bool outside_cone = false;  ///< the approach lies outside the constraints' cone
  bool too_wide = false;      ///< (Graspable only) opening_width exceeds max_width
  /// A grasp the map would keep that meets the constraints.
  bool accepted() const { return outcome == PoseOutcome::Graspable && !outside_cone && !too_wide; }
  /// The grade (NaN unless Rejected or Graspable).
  double grade() const;
};

/// Why a pose is not accepted, as the plan's `rejected` keys name it (collision_table,
/// collision_object, collision_other_clusters, too_few_contacts, support, friction_cone,
/// centroid_distance, push, friction_load, approach_cone, max_width), or "accepted". The map's
/// reasons come first, then the cone, then the width, as the planner applies them.
std::string pose_reason(const PoseGrade& grade);

/// Constant: an object model (with its support and obstacle points, as the map was built), the
/// gripper and the map's parameters; grade() may run concurrently with one EvaluationWorkspace per
/// thread. At a map cell's pose (object frame, its stored position and quaternion) it gives that
/// cell's outcome and values bit for bit.
class PoseEvaluator {
 public:
  /// `grid`: the map's grid (none: map_grid(object, gripper, params)). world_from_object places the
  /// object frame in the world (GraspMap::input_from_object of a plan's map).
  PoseEvaluator(std::shared_ptr<const ObjectModel> object, GripperModel gripper, const MapParams& params,
                const std::optional<GridSpec>& grid = std::nullopt,
                const Eigen::Isometry3d& world_from_object = Eigen::Isometry3d::Identity(),
                PoseConstraints constraints = {});
  ~PoseEvaluator();
  PoseEvaluator(const PoseEvaluator&) = delete;
  PoseEvaluator& operator=(const PoseEvaluator&) = delete;

  /// Grades the wrist at object_from_wrist (object frame).
  PoseGrade grade(const Eigen::Isometry3d& object_from_wrist, EvaluationWorkspace& workspace) const;
  /// The same with a position and a quaternion (normalised unless unit to 1e-12), object frame:
  /// a stored cell's position and rotation give its values bit for bit.
  PoseGrade grade(const Eigen::Vector3d& position, const Eigen::Quaterniond& rotation,
                  EvaluationWorkspace& workspace) const;
  /// Grades the wrist at world_from_wrist (the planner's world frame).
  PoseGrade grade_world(const Eigen::Isometry3d& world_from_wrist, EvaluationWorkspace& workspace) const;

  /// What the open gripper and its approach corridor at world_from_wrist meet first: the support
  /// (the table), the object's points, the obstacle points, or nothing (the simulation's first test).
  CollisionCause open_gripper_collision_world(const Eigen::Isometry3d& world_from_wrist) const;

  const CellEvaluator& cell_evaluator() const { return *evaluator_; }
  const ObjectModel& object() const { return *object_; }
  const GripperModel& gripper() const { return *gripper_; }
  const Eigen::Isometry3d& world_from_object() const { return world_from_object_; }
  const PoseConstraints& constraints() const { return constraints_; }

 private:
  std::shared_ptr<const ObjectModel> object_;
  std::unique_ptr<const GripperModel> gripper_;
  std::unique_ptr<const CellEvaluator> evaluator_;
  AcceptanceParams acceptance_;
  Eigen::Isometry3d world_from_object_;
  Eigen::Isometry3d object_from_world_;
  PoseConstraints constraints_;
  Eigen::Vector3d direction_object_ = Eigen::Vector3d::UnitZ();  ///< the cone's axis, object frame
};

}  // namespace graspmap
