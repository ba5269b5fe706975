// The physics trial with a table (include/graspmap/physics.hpp, docs/validation.md, "The table"):
// the object settles on it under gravity along -normal, an open gripper below it is rejected, a
// top-down grasp of a box resting on it holds, the first jaw pushes the box across it, and the
// gripper's drive (force, close_speed) replaces PhysicsParams' fallbacks.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

#include "analytic_shapes.hpp"
#include "graspmap/gripper.hpp"
#include "graspmap/physics.hpp"
#include "physics_protocols.hpp"

namespace graspmap {
namespace {

using test::box_object;
using test::describe;
using test::short_protocol;

using test::parallel_gripper;
using test::top_down_pose;

// A 4 x 6 x 6 cm box centred at the origin; its bottom face z = -3 cm rests on the table.
const Eigen::Vector3d kRestingBox(0.04, 0.06, 0.06);
const SupportPlane kTable{Eigen::Vector3d::UnitZ(), 0.03};  // z = -0.03

TEST(PhysicsTable, OpenGripperBelowTheTableIsRejected) {
  // Approach from below (wrist z = object +z), the pads on the box's side faces: without a table
  // a good grasp, with the table the palm is 3.5 cm under it.
  Eigen::Isometry3d from_below = Eigen::Isometry3d::Identity();
  from_below.translation() = Eigen::Vector3d(0, 0, -0.065);
  TrialWorkspace ws;
  const PhysicsTrial floating(box_object(kRestingBox), parallel_gripper(), short_protocol());
  const TrialResult free_result = floating.run(from_below, ws);
  EXPECT_EQ(free_result.outcome, TrialOutcome::Success) << describe(free_result);

  const PhysicsTrial on_table(box_object(kRestingBox), parallel_gripper(), short_protocol(), kTable);
  const TrialResult r = on_table.run(from_below, ws);
  EXPECT_EQ(r.outcome, TrialOutcome::TableCollision) << describe(r);
  EXPECT_FALSE(r.feasible());
  EXPECT_STREQ(to_string(r.outcome), "table_collision");
  // The palm box spans z in [-0.105, -0.065]: its lowest point is 7.5 cm below the table.
  EXPECT_NE(r.detail.find("palm is 75.0 mm below the table"), std::string::npos) << r.detail;
  EXPECT_EQ(r.sim_time, 0.0);
}

TEST(PhysicsTable, PadsBelowTheTableByMoreThanTheToleranceAreRejectedWithinItTheyClose) {
  // Fingers 6.55 cm long (pads 2 cm tall) from a wrist 3.5 cm above the box centre: the pads' lower
  // edge 0.5 mm below the table, within penetration_tolerance (1 mm); 7 cm long: 5 mm below.
  TrialWorkspace ws;
  const PhysicsTrial within(box_object(kRestingBox),
                            parallel_gripper(0.085, Closing::Symmetric, 0.02, 0.02, 0.0655), short_protocol(),
                            kTable);
  const TrialResult ok = within.run(top_down_pose({0, 0, 0.035}), ws);
  EXPECT_TRUE(ok.feasible()) << describe(ok);
  // The gripper meets the table penetration_tolerance lower: the pads close and hold the box.
  EXPECT_EQ(ok.outcome, TrialOutcome::Success) << describe(ok);

  const PhysicsTrial below(box_object(kRestingBox),
                           parallel_gripper(0.085, Closing::Symmetric, 0.02, 0.02, 0.07), short_protocol(),
                           kTable);
  const TrialResult r = below.run(top_down_pose({0, 0, 0.035}), ws);
  EXPECT_EQ(r.outcome, TrialOutcome::TableCollision) << describe(r);
  EXPECT_NE(r.detail.find("pad 1 is 5.0 mm below the table (penetration_tolerance 1.0 mm)"),
            std::string::npos)
      << r.detail;
}

TEST(PhysicsTable, TopDownGraspOfABoxRestingOnTheTableSucceeds) {
  const PhysicsParams params;  // the full protocol
  const PhysicsTrial trial(box_object(kRestingBox), parallel_gripper(), params, kTable);
  ASSERT_TRUE(trial.table());
  // The box already lies on the table: settling moves it by the contact's compliance only.
  EXPECT_LT(trial.settled_pose().translation().norm(), 2e-4);
  EXPECT_LT(Eigen::AngleAxisd(trial.settled_pose().linear()).angle(), 1e-3);
  TrialWorkspace ws;
  TrialRecord record;
  const TrialResult r = trial.run(top_down_pose({0, 0, 0.035}), ws, &record);
  EXPECT_EQ(r.outcome, TrialOutcome::Success) << describe(r);
  EXPECT_EQ(r.pads_in_contact, 2);
  EXPECT_LT(r.slip, 0.005);
  // Lifted along the table's normal by lift_height: the box ends 10 cm higher.
  ASSERT_FALSE(record.object.empty());
  EXPECT_NEAR(record.object.back().translation().z(), params.lift_height, 0.005);
  EXPECT_NEAR(record.object.back().translation().x(), 0.0, 0.005);
}

TEST(PhysicsTable, TrialsOnATableAreBitIdenticalInAnyWorkspaceAndOrder) {
  const PhysicsTrial trial(box_object(kRestingBox), parallel_gripper(), short_protocol(), kTable);
  TrialWorkspace a, b;
  const TrialResult first = trial.run(top_down_pose({-0.005, 0, 0.035}), a);
  (void)trial.run(top_down_pose({0.004, 0.01, 0.035}), a);  // another trial in between
  const TrialResult again = trial.run(top_down_pose({-0.005, 0, 0.035}), a);
  const TrialResult other = trial.run(top_down_pose({-0.005, 0, 0.035}), b);
  for (const TrialResult* r : {&again, &other}) {
    EXPECT_EQ(r->outcome, first.outcome);
    EXPECT_EQ(r->slip, first.slip);  // bit-identical
    EXPECT_EQ(r->sim_time, first.sim_time);
    EXPECT_EQ(r->detail, first.detail);
  }
  EXPECT_EQ(first.outcome, TrialOutcome::Success) << describe(first);
}

TEST(PhysicsTable, TheObjectSettlesOnTheTableUnderGravityAlongMinusTheNormal) {
  // The table 1 cm under the box: it falls onto it and rests.
  PhysicsParams params = short_protocol();
  const PhysicsTrial trial(box_object(kRestingBox), parallel_gripper(), params,
                           SupportPlane{Eigen::Vector3d::UnitZ(), 0.04});
  EXPECT_NEAR(trial.settled_pose().translation().z(), -0.01, 2e-4);
  EXPECT_NEAR(trial.settled_pose().translation().head<2>().norm(), 0.0, 2e-5);
  EXPECT_LT(Eigen::AngleAxisd(trial.settled_pose().linear()).angle(), 1e-3);
  // A wall: the plane x = -0.03 with normal +x, 1 cm beside the box's -x face; gravity along -x.
  const PhysicsTrial wall(box_object(kRestingBox), parallel_gripper(), params,
                          SupportPlane{Eigen::Vector3d::UnitX(), 0.03});
  EXPECT_NEAR(wall.settled_pose().translation().x(), -0.01, 2e-4);
  EXPECT_NEAR(wall.settled_pose().translation().tail<2>().norm(), 0.0, 2e-5);
  // The object's plane x = -0.03 and the gripper's, penetration_tolerance (1 mm) beyond it.
  EXPECT_NE(wall.mjcf().find("name=\"table\" type=\"plane\" size=\"0 0 1\" pos=\"-0.03 0 0\""),
            std::string::npos)
      << wall.mjcf();
  EXPECT_NE(wall.mjcf().find("name=\"table_gripper\" type=\"plane\" size=\"0 0 1\" pos=\"-0.031 0 0\""),
            std::string::npos);
  const PhysicsTrial floating(box_object(kRestingBox), parallel_gripper(), params);
  EXPECT_EQ(floating.mjcf().find("name=\"table\""), std::string::npos);
  EXPECT_FALSE(floating.table());
  EXPECT_TRUE(floating.settled_pose().isApprox(Eigen::Isometry3d::Identity()));
}

TEST(PhysicsTable, TheFirstJawToTouchPushesTheBoxAcrossTheTable) {
  // Wrist 1 cm off-centre toward -x: finger 2's pad (+x side) is 1.25 cm from the box's +x face
  // and finger 1's 3.25 cm from the -x face; the coupled jaws close alike, so finger 2 touches
  // first and pushes the box 1 cm toward -x across the table until both touch.
  TrialWorkspace ws;
  const PhysicsTrial trial(box_object(kRestingBox), parallel_gripper(), short_protocol(), kTable);
  TrialRecord record;
  record.stride = 1;
  const TrialResult r = trial.run(top_down_pose({-0.01, 0, 0.035}), ws, &record);
  EXPECT_EQ(r.outcome, TrialOutcome::Success) << describe(r);
  std::size_t last_close = 0;
  for (std::size_t i = 0; i < record.phase.size(); ++i)
    if (record.phase[i] == "close") last_close = i;
  const Eigen::Vector3d closed = record.object[last_close].translation();
  EXPECT_NEAR(closed.x(), -0.01, 0.001);  // centred between the jaws
  EXPECT_NEAR(closed.z(), 0.0, 5e-4);     // still on the table
}

TEST(PhysicsDrive, TheGrippersForceAndSpeedReplaceTheFallbacksUnlessGiven) {
  GripperModel g = parallel_gripper();
  PhysicsParams p;
  EXPECT_EQ(resolve_drive(p, g).finger_force, kDefaultFingerForce);
  EXPECT_EQ(resolve_drive(p, g).close_speed, kDefaultCloseSpeed);
  g.force = 70;
  g.close_speed = 0.05;
  EXPECT_EQ(resolve_drive(p, g).finger_force, 70);
  EXPECT_EQ(resolve_drive(p, g).close_speed, 0.05);
  p.finger_force = 30;  // given (a CLI flag): wins
  EXPECT_EQ(resolve_drive(p, g).finger_force, 30);
  EXPECT_EQ(resolve_drive(p, g).close_speed, 0.05);
  const PhysicsTrial trial(box_object(kRestingBox), g, PhysicsParams{});
  EXPECT_EQ(trial.params().finger_force, 70);
  EXPECT_EQ(trial.params().close_speed, 0.05);
  // The motor's force limit and the damping force / speed are the gripper's.
  EXPECT_NE(trial.mjcf().find("ctrlrange=\"0 70\""), std::string::npos);
  EXPECT_NE(trial.mjcf().find("damping=\"1400\""), std::string::npos);
}

}  // namespace
}  // namespace graspmap
