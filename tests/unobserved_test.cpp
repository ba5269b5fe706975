// PlanParams::avoid_unobserved on a single view of the planner's box scene (the camera low on the
// -x side): the space behind the box, where an unseen box stands, is unobserved; grasps that
// approach from there are rejected with the reason `unobserved`, grasps from the camera's side are
// kept, and without the flag the grasps from behind are kept.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "analytic_shapes.hpp"
#include "graspmap/planner.hpp"
#include "graspmap/unobserved_space.hpp"
#include "plan_scenes.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

using test::kObjectCenter;
using test::kObjectSize;

const Eigen::Vector3d kLowEye(-0.5, 0, 0.3);

// Whether the segment from the camera to p passes through the object box (slab test, the end
// point itself excluded by a small margin).
bool hidden_by_object(const Eigen::Vector3d& p) {
  const Eigen::Vector3d lo = kObjectCenter - 0.5 * kObjectSize, hi = kObjectCenter + 0.5 * kObjectSize;
  const Eigen::Vector3d d = p - kLowEye;
  double t0 = 0, t1 = 1 - 1e-3;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (kLowEye[a] < lo[a] || kLowEye[a] > hi[a]) return false;
      continue;
    }
    double ta = (lo[a] - kLowEye[a]) / d[a], tb = (hi[a] - kLowEye[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

// The object box whole (as if known from more views: a single view of a box shows no two opposed
// faces to grasp) and the part of the table the camera at kLowEye sees past it.
Cloud single_view_scene_world() {
  const Cloud all = test::table_scene_world(false);
  Cloud out;
  out.source = "single view";
  for (std::size_t i = 0; i < all.points.size(); ++i) {
    const Eigen::Vector3d& p = all.points[i];
    if (p.z() < 1e-9 && hidden_by_object(p)) continue;
    out.points.push_back(p);
    out.normals.push_back(all.normals[i]);
  }
  return out;
}

const Eigen::Isometry3d& low_view() {
  static const Eigen::Isometry3d pose = test::camera_looking_at_origin(kLowEye);
  return pose;
}

PlanResult plan_view(PlanParams p) {
  const Cloud scene = test::in_camera_frame(single_view_scene_world(), low_view());
  return Planner(test::parallel_gripper(), p).plan(scene, low_view());
}

// Quick parameters, only approaches within 30 degrees of `direction` (world: the way the gripper moves).
PlanParams along(const Eigen::Vector3d& direction, bool avoid) {
  PlanParams p = test::quick_plan_params(10);
  p.approach_direction = direction;
  p.approach_cone = 30 * std::numbers::pi / 180;
  p.avoid_unobserved = avoid;
  return p;
}

TEST(AvoidUnobserved, RejectsApproachesFromBehindTheObjectAndKeepsThoseFromTheCamerasSide) {
  // From behind: the gripper moves along -x, toward the camera, through the box's shadow.
  const PlanResult behind_off = plan_view(along(-Eigen::Vector3d::UnitX(), false));
  ASSERT_FALSE(behind_off.grasps.empty()) << "the seen geometry alone leaves grasps from behind";
  EXPECT_EQ(behind_off.counts.unobserved, 0);
  EXPECT_FALSE(behind_off.unobserved_space);

  const PlanResult behind_on = plan_view(along(-Eigen::Vector3d::UnitX(), true));
  ASSERT_TRUE(behind_on.unobserved_space);
  EXPECT_TRUE(behind_on.grasps.empty());
  EXPECT_GT(behind_on.counts.unobserved, 0);
  EXPECT_NE(behind_on.hint.find("did not see"), std::string::npos) << behind_on.hint;

  // The unseen box behind the object: 3 to 7 cm behind its back face, 4 cm tall, in its shadow.
  const UnobservedSpace& space = *behind_on.unobserved_space;
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.05, 0, 0.02), Eigen::Vector3d(0.07, 0.01, 0.035),
                                   Eigen::Vector3d(0.09, -0.01, 0.01)})
    EXPECT_TRUE(space.unobserved(p)) << p.transpose();
  // Seen: in front of the object, above the table in front of it.
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(-0.1, 0, 0.05), Eigen::Vector3d(-0.05, 0.05, 0.02)})
    EXPECT_FALSE(space.unobserved(p)) << p.transpose();
  // Behind the table (below it) and outside the view are unobserved.
  EXPECT_TRUE(space.unobserved(Eigen::Vector3d(-0.1, 0, -0.05)));
  EXPECT_TRUE(space.unobserved(Eigen::Vector3d(0, 0.6, 0.05)));

  // From the camera's side: the gripper moves along +x, its palm in seen space.
  const PlanResult front_off = plan_view(along(Eigen::Vector3d::UnitX(), false));
  const PlanResult front_on = plan_view(along(Eigen::Vector3d::UnitX(), true));
  ASSERT_FALSE(front_on.grasps.empty()) << front_on.hint;
  EXPECT_EQ(front_on.grasps.size(), front_off.grasps.size());
  for (std::size_t i = 0; i < front_on.grasps.size(); ++i)
    EXPECT_EQ(front_on.grasps[i].cell.cell_id, front_off.grasps[i].cell.cell_id);
}

TEST(AvoidUnobserved, SameGraspsForOneAndTwoThreads) {
  PlanParams p = test::quick_plan_params(20);
  p.avoid_unobserved = true;
  p.map.threads = 1;
  const PlanResult one = plan_view(p);
  p.map.threads = 2;
  const PlanResult two = plan_view(p);
  EXPECT_GT(one.counts.unobserved, 0);
  EXPECT_EQ(one.counts.unobserved, two.counts.unobserved);
  ASSERT_EQ(one.grasps.size(), two.grasps.size());
  for (std::size_t i = 0; i < one.grasps.size(); ++i) {
    EXPECT_EQ(one.grasps[i].cell.cell_id, two.grasps[i].cell.cell_id);
    EXPECT_EQ(one.grasps[i].world_from_wrist.matrix(), two.grasps[i].world_from_wrist.matrix());
  }
}

TEST(AvoidUnobserved, BadParametersNameTheField) {
  PlanParams p;
  p.unobserved_tolerance = 0;
  EXPECT_GRASPMAP_ERROR(check(p), "PlanParams::unobserved_tolerance");
  p = PlanParams{};
  p.unobserved_margin = -1;
  EXPECT_GRASPMAP_ERROR(check(p), "PlanParams::unobserved_margin");
}

}  // namespace
}  // namespace graspmap
