// The gripper YAML's optional drive fields `force` (N) and `close_speed` (m/s) (docs/gripper.md):
// read when present, absent otherwise, checked with the file and field named; the shipped
// grippers carry their data-sheet values.
#include <gtest/gtest.h>

#include <string>

#include "graspmap/gripper.hpp"
#include "graspmap/gripper_io.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

const std::string kParallel =
    "name: p\nkind: parallel\npalm: {width: 0.08, depth: 0.07, height: 0.09}\nmax_aperture: 0.085\n"
    "finger_length: 0.06\npad: {width: 0.022, height: 0.0375, thickness: 0.008}\n";

TEST(GripperDrive, AbsentFieldsStayEmpty) {
  const GripperModel g = parse_gripper(kParallel, "p.yaml");
  EXPECT_FALSE(g.force);
  EXPECT_FALSE(g.close_speed);
}

TEST(GripperDrive, PresentFieldsAreRead) {
  const GripperModel g = parse_gripper(kParallel + "force: 70\nclose_speed: 0.05\n", "p.yaml");
  ASSERT_TRUE(g.force && g.close_speed);
  EXPECT_EQ(*g.force, 70);
  EXPECT_EQ(*g.close_speed, 0.05);
}

TEST(GripperDrive, BadValuesAreRejectedWithTheFieldNamed) {
  EXPECT_GRASPMAP_ERROR(parse_gripper(kParallel + "force: -5\n", "g.yaml"),
                        "g.yaml: field 'force': must be > 0, got -5 (line 7)");
  EXPECT_GRASPMAP_ERROR(parse_gripper(kParallel + "force: 0\n", "g.yaml"),
                        "field 'force': must be > 0, got 0");
  EXPECT_GRASPMAP_ERROR(parse_gripper(kParallel + "force: .nan\n", "g.yaml"),
                        "field 'force': must be a finite number, got nan");
  EXPECT_GRASPMAP_ERROR(parse_gripper(kParallel + "force: strong\n", "g.yaml"),
                        "field 'force': expected a number, got 'strong'");
  EXPECT_GRASPMAP_ERROR(parse_gripper(kParallel + "force: 1e6\n", "g.yaml"),
                        "field 'force': must be <= 10000 N (SI units), got 1e+06");
  EXPECT_GRASPMAP_ERROR(parse_gripper(kParallel + "close_speed: -0.1\n", "g.yaml"),
                        "g.yaml: field 'close_speed': must be > 0, got -0.1 (line 7)");
  EXPECT_GRASPMAP_ERROR(parse_gripper(kParallel + "close_speed: .inf\n", "g.yaml"),
                        "field 'close_speed': must be a finite number, got inf");
  // 150 mm/s written as 150: a unit mix-up.
  EXPECT_GRASPMAP_ERROR(parse_gripper(kParallel + "close_speed: 150\n", "g.yaml"),
                        "field 'close_speed': must be <= 2 m/s (SI units), got 150");
  EXPECT_GRASPMAP_ERROR(parse_gripper(kParallel + "close_speed: [0.1]\n", "g.yaml"),
                        "field 'close_speed': expected a number, got a list");
}

TEST(GripperDrive, ShippedGrippersCarryTheirDataSheetValues) {
  const auto shipped = [](const std::string& name) { return load_gripper(test::shipped_gripper(name)); };
  const GripperModel robotiq = shipped("robotiq-2f85"), franka = shipped("franka-hand"),
                     radial = shipped("radial-3f");
  EXPECT_EQ(robotiq.force, 235.0);
  EXPECT_EQ(robotiq.close_speed, 0.15);
  EXPECT_EQ(franka.force, 70.0);
  EXPECT_EQ(franka.close_speed, 0.05);
  EXPECT_EQ(radial.force, 40.0);
  EXPECT_EQ(radial.close_speed, 0.05);
}

}  // namespace
}  // namespace graspmap
