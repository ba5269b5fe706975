// A graspmap pose region as an OMPL goal (docs/planning.md, "Pose regions"): a free-flying open
// gripper (SE(3) state space) in a table scene plans from a pose above the table to a grasp drawn
// from the plan's largest pose region.
//
//   graspmap_ompl_goal_region
//
// The scene is the synthetic one of tests/plan_scenes.hpp (a 5 x 5 x 10 cm box on a table with a
// 4 x 4 x 8 cm box beside it, seen from above; world z up, the table at z = 0), the gripper a
// parallel jaw of 8.5 cm, grasps top-down within 45 degrees. A robot's node would pass its capture,
// camera pose and gripper to the Planner instead.
// The goal samples the region (RegionSampler) and keeps the samples the pose evaluator accepts with
// at least the region's mean cell grade; isSatisfied and distanceGoal use the region's extent and
// the evaluator. States are valid when the
// open gripper and its approach corridor clear the table, the object and the other clusters (the
// simulation's own collision test, PoseEvaluator::open_gripper_collision_world). Exit 0 when an
// exact path was found and its last pose is accepted by the pose evaluator.
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cstdio>
#include <exception>
#include <memory>

#include "graspmap/planner.hpp"
#include "graspmap/pose_evaluator.hpp"
#include "graspmap/pose_regions.hpp"
#include "plan_scenes.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

Eigen::Isometry3d pose_of(const ob::State* state) {
  const auto* s = state->as<ob::SE3StateSpace::StateType>();
  const ob::SO3StateSpace::StateType& r = s->rotation();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
  pose.translation() = Eigen::Vector3d(s->getX(), s->getY(), s->getZ());
  return pose;
}

void set_state(const Eigen::Isometry3d& pose, ob::State* state) {
  auto* s = state->as<ob::SE3StateSpace::StateType>();
  s->setXYZ(pose.translation().x(), pose.translation().y(), pose.translation().z());
  const Eigen::Quaterniond q(pose.linear());
  s->rotation().x = q.x(), s->rotation().y = q.y(), s->rotation().z = q.z(), s->rotation().w = q.w();
}

// The goal: wrist poses inside one pose region (world frame) that the pose evaluator accepts with
// at least `min_grade`.
class RegionGoal : public ob::GoalSampleableRegion {
 public:
  RegionGoal(const ob::SpaceInformationPtr& si, const graspmap::RegionSampler& sampler,
             const graspmap::PoseEvaluator& evaluator, double min_grade)
      : ob::GoalSampleableRegion(si), sampler_(sampler), evaluator_(evaluator), min_grade_(min_grade) {
    setThreshold(1e-9);
  }

  // Draws the region's samples in order and returns the next one good enough.
  void sampleGoal(ob::State* state) const override {
    for (int tries = 0; tries < 100000; ++tries) {
      const Eigen::Isometry3d world_from_wrist = evaluator_.world_from_object() * sampler_.sample(next_++);
      if (good(world_from_wrist)) {
        set_state(world_from_wrist, state);
        return;
      }
    }
    throw std::runtime_error("the region's samples are all rejected");
  }
  unsigned int maxSampleCount() const override { return 1u << 30; }

  // The region's distance (0 inside its cells' extent), in the object frame.
  double distanceGoal(const ob::State* state) const override {
    return sampler_.distance(evaluator_.world_from_object().inverse(Eigen::Isometry) * pose_of(state));
  }
  bool isSatisfied(const ob::State* state) const override {
    return distanceGoal(state) <= getThreshold() && good(pose_of(state));
  }

 private:
  bool good(const Eigen::Isometry3d& world_from_wrist) const {
    const graspmap::PoseGrade g = evaluator_.grade_world(world_from_wrist, workspace_);
    return g.accepted() && g.grade() >= min_grade_;
  }

  const graspmap::RegionSampler& sampler_;
  const graspmap::PoseEvaluator& evaluator_;
  double min_grade_;
  mutable std::uint64_t next_ = 0;
  mutable graspmap::EvaluationWorkspace workspace_;  // OMPL's RRTConnect calls the goal from one thread
};

int run() {
  using namespace graspmap;
  const Eigen::Isometry3d world_from_camera = test::camera_looking_at_origin({-0.3, -0.4, 0.5});
  const Cloud scene = test::in_camera_frame(test::table_scene_world(true), world_from_camera);
  PlanParams params;
  params.map.resolution = 0.01;
  params.approach_direction = Eigen::Vector3d(0, 0, -1);
  params.approach_cone = 45 * 3.14159265358979323846 / 180;
  params.regions.enabled = true;
  params.regions.samples = 50;
  params.regions.max_regions = 3;
  const Planner planner(test::parallel_gripper(), params);
  const PlanResult plan = planner.plan(scene, world_from_camera);
  if (!plan.regions || plan.regions->regions.empty()) {
    std::fprintf(stderr, "no pose region: %s\n", plan.hint.c_str());
    return 1;
  }
  const PoseRegion& region = plan.regions->regions.front();
  std::printf(
      "plan: %zu grasps; %zu pose regions of %zu cells; region 0: %zu cells, best grade %.4f, %d of %d "
      "samples accepted\n",
      plan.grasps.size(), plan.regions->found, plan.regions->cells, region.cell_ids.size(), region.best_grade,
      region.samples_accepted, region.samples);
  const std::shared_ptr<const PoseEvaluator> evaluator = planner.pose_evaluator(plan);
  const RegionSampler sampler(region, plan.map.grid, 1);

  ompl::RNG::setSeed(1);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  auto space = std::make_shared<ob::SE3StateSpace>();
  ob::RealVectorBounds bounds(3);
  bounds.setLow(0, -0.3), bounds.setHigh(0, 0.3);
  bounds.setLow(1, -0.3), bounds.setHigh(1, 0.3);
  bounds.setLow(2, 0.0), bounds.setHigh(2, 0.5);
  space->setBounds(bounds);
  space->setLongestValidSegmentFraction(0.005);
  og::SimpleSetup setup(space);
  setup.setStateValidityChecker([&](const ob::State* state) {
    return evaluator->open_gripper_collision_world(pose_of(state)) == CollisionCause::None;
  });
  ob::ScopedState<ob::SE3StateSpace> start(space);
  set_state(test::top_down_pose({0.0, -0.2, 0.35}), start.get());  // above the table, beside the object
  setup.setStartState(start);
  // Goal poses at least as good as the region's cells on average.
  setup.setGoal(
      std::make_shared<RegionGoal>(setup.getSpaceInformation(), sampler, *evaluator, region.mean_grade));
  setup.setPlanner(std::make_shared<og::RRTConnect>(setup.getSpaceInformation()));
  const ob::PlannerStatus status = setup.solve(10.0);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    std::fprintf(stderr, "no exact path: %s\n", status.asString().c_str());
    return 1;
  }
  og::PathGeometric& path = setup.getSolutionPath();
  path.interpolate();
  const Eigen::Isometry3d end = pose_of(path.getStates().back());
  EvaluationWorkspace workspace;
  const PoseGrade grade = evaluator->grade_world(end, workspace);
  const Eigen::Quaterniond q(end.linear());
  std::printf(
      "path: %zu states, valid %s; ends at wrist [%+.4f %+.4f %+.4f] m q_wxyz [%+.4f %+.4f %+.4f %+.4f] (%s "
      "frame): %s, grade %.4f, inside region 0: %s\n",
      path.getStateCount(), path.check() ? "yes" : "no", end.translation().x(), end.translation().y(),
      end.translation().z(), q.w(), q.x(), q.y(), q.z(), plan.frame_id.c_str(), pose_reason(grade).c_str(),
      grade.grade(),
      sampler.contains(evaluator->world_from_object().inverse(Eigen::Isometry) * end) ? "yes" : "no");
  return grade.accepted() && grade.grade() >= region.mean_grade && path.check() ? 0 : 1;
}

}  // namespace

int main() {
  try {
    return run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "graspmap_ompl_goal_region: error: %s\n", e.what());
    return 1;
  }
}
