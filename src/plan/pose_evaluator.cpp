// The pose-level evaluator (include/graspmap/pose_evaluator.hpp): the map's cell evaluator at any
// wrist pose, then the plan's approach cone and width, with the planner's own tests.
#include "graspmap/pose_evaluator.hpp"

#include <cmath>

#include "graspmap/error.hpp"
#include "graspmap/planner.hpp"
#include "plan/selection.hpp"

namespace graspmap {

PoseConstraints pose_constraints(const PlanParams& params) {
  PoseConstraints c;
  c.approach_direction = params.approach_direction;
  c.approach_cone = params.approach_cone;
  c.max_width = params.max_width;
  return c;
}

double PoseGrade::grade() const {
  return outcome == PoseOutcome::Rejected || outcome == PoseOutcome::Graspable
             ? cell.measures[kGrade]
             : std::numeric_limits<double>::quiet_NaN();
}

std::string pose_reason(const PoseGrade& g) {
  switch (g.outcome) {
    case PoseOutcome::Collision:
      return g.collision == CollisionCause::Support    ? "collision_table"
             : g.collision == CollisionCause::Obstacle ? "collision_other_clusters"
                                                       : "collision_object";
    case PoseOutcome::TooFewContacts:
      return "too_few_contacts";
    case PoseOutcome::Rejected:
      switch (g.failed_test) {
        case AcceptanceTest::Support:
          return "support";
        case AcceptanceTest::FrictionCone:
          return "friction_cone";
        case AcceptanceTest::CentroidDistance:
          return "centroid_distance";
        case AcceptanceTest::Push:
          return "push";
        default:
          return "friction_load";
      }
    case PoseOutcome::Graspable:
      break;
  }
  if (g.outside_cone) return "approach_cone";
  if (g.too_wide) return "max_width";
  return "accepted";
}

PoseEvaluator::PoseEvaluator(std::shared_ptr<const ObjectModel> object, GripperModel gripper,
                             const MapParams& params, const std::optional<GridSpec>& grid,
                             const Eigen::Isometry3d& world_from_object, PoseConstraints constraints)
    : object_(std::move(object)),
      gripper_(std::make_unique<const GripperModel>(std::move(gripper))),
      acceptance_(params.acceptance),
      world_from_object_(world_from_object),
      constraints_(std::move(constraints)) {
  if (!object_) throw Error("PoseEvaluator: no object model");
  check(params);
  check_rigid(world_from_object_, "world_from_object");
  if (constraints_.approach_direction &&
      !(constraints_.approach_direction->allFinite() && constraints_.approach_direction->norm() > 0))
    throw Error("PoseConstraints::approach_direction: must be a finite non-zero vector");
  if (!(constraints_.approach_cone >= 0)) throw Error("PoseConstraints::approach_cone: must be >= 0");
  if (!(constraints_.max_width > 0)) throw Error("PoseConstraints::max_width: must be > 0");
  evaluator_ = std::make_unique<const CellEvaluator>(
      *object_, *gripper_, grid ? *grid : map_grid(*object_, *gripper_, params), params);
  object_from_world_ = world_from_object_.inverse(Eigen::Isometry);
  if (constraints_.approach_direction)
    direction_object_ =
        world_from_object_.linear().transpose() * constraints_.approach_direction->normalized();
}

PoseEvaluator::~PoseEvaluator() = default;

PoseGrade PoseEvaluator::grade(const Eigen::Vector3d& position, const Eigen::Quaterniond& rotation,
                               EvaluationWorkspace& workspace) const {
  PoseGrade g;
  g.outcome = evaluator_->evaluate_pose(position, rotation, workspace, g.cell);
  if (g.outcome == PoseOutcome::Collision) g.collision = workspace.grasp.collision;
  const bool grasp = g.outcome == PoseOutcome::Rejected || g.outcome == PoseOutcome::Graspable;
  if (g.outcome == PoseOutcome::Rejected)
    g.failed_test = failed_acceptance_test(g.cell.measures, acceptance_);
  if (grasp) g.opening_width = detail::opening_width(detail::pads_at_contact(*gripper_, g.cell));
  // The approach the planner tests: the rotation's z axis, as a stored cell's.
  const Eigen::Quaterniond q = grasp ? g.cell.rotation : rotation.normalized();
  if (detail::cone_limits(constraints_.approach_direction, constraints_.approach_cone))
    g.outside_cone = detail::outside_cone(q.toRotationMatrix().col(2), direction_object_,
                                          constraints_.approach_cone, std::cos(constraints_.approach_cone));
  g.too_wide = g.outcome == PoseOutcome::Graspable && g.opening_width > constraints_.max_width;
  return g;
}

PoseGrade PoseEvaluator::grade(const Eigen::Isometry3d& object_from_wrist,
                               EvaluationWorkspace& workspace) const {
  return grade(object_from_wrist.translation(), Eigen::Quaterniond(object_from_wrist.linear()), workspace);
}

PoseGrade PoseEvaluator::grade_world(const Eigen::Isometry3d& world_from_wrist,
                                     EvaluationWorkspace& workspace) const {
  return grade(object_from_world_ * world_from_wrist, workspace);
}

CollisionCause PoseEvaluator::open_gripper_collision_world(const Eigen::Isometry3d& world_from_wrist) const {
  return evaluator_->simulator().open_gripper_collision(object_from_world_ * world_from_wrist);
}

}  // namespace graspmap
