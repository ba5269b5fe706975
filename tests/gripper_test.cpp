// Tests of the gripper model: shipped grippers, geometry of each kind, reach(), and every
// validation error (docs/gripper.md).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <sstream>
#include <string>

#include "graspmap/error.hpp"
#include "graspmap/gripper.hpp"
#include "graspmap/gripper_io.hpp"

namespace graspmap {
namespace {

constexpr double kTol = 1e-12;

std::string shipped(const std::string& name) {
  return std::string(GRASPMAP_SOURCE_DIR) + "/grippers/" + name;
}
std::string fixture(const std::string& name) {
  return std::string(GRASPMAP_SOURCE_DIR) + "/tests/data/grippers/" + name;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// `text` with `from` (which must occur) replaced by `to`.
std::string edit(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "test bug: '" << from << "' not in\n" << text;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

/// The message of the graspmap::Error thrown by `fn` (fails the test if none is thrown).
template <class Fn>
std::string error_of(Fn&& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected graspmap::Error, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected graspmap::Error, nothing was thrown";
  return {};
}

/// Parses `yaml` as "bad.yaml" and checks the error: one line, starting with the file name, and
/// containing every one of `parts` (the field path, the problem).
void expect_error(const std::string& yaml, std::initializer_list<std::string> parts) {
  const std::string msg = error_of([&] { parse_gripper(yaml, "grippers/bad.yaml"); });
  SCOPED_TRACE("message: " + msg + "\nyaml:\n" + yaml);
  EXPECT_EQ(msg.rfind("grippers/bad.yaml: ", 0), 0u) << "must start with the file name";
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "must be one line";
  for (const std::string& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "missing '" << p << "'";
}

const std::string kParallel = R"(name: test-parallel
kind: parallel
tcp_offset: 0.05
palm:
  width: 0.08
  depth: 0.07
  height: 0.09
max_aperture: 0.085
min_aperture: 0.0
finger_length: 0.06
closing: symmetric
pad:
  width: 0.022
  height: 0.0375
  thickness: 0.008
)";

const std::string kRadial = R"(name: test-radial
kind: radial
palm:
  width: 0.1
  depth: 0.1
  height: 0.12
finger_count: 3
open_radius: 0.06
closed_radius: 0.012
finger_length: 0.075
pad:
  width: 0.02
  height: 0.044
  thickness: 0.01
)";

const std::string kCustom = R"(name: test-custom
kind: custom
palm:
  width: 0.02
  depth: 0.02
  height: 0.01
fingers:
  - base: [-0.05, 0, 0.1]
    direction: [2, 0, 0]
    travel: 0.03
    pad: {width: 0.02, height: 0.04, thickness: 0.01}
  - base: [0.05, 0, 0.1]
    direction: [-1, 0, 0]
    travel: 0.03
    pad: {width: 0.02, height: 0.04, thickness: 0.01}
)";

// ---------------------------------------------------------------- shipped grippers

TEST(GripperShipped, AllLoad) {
  for (const char* name : {"robotiq-2f85", "franka-hand", "radial-3f"}) {
    SCOPED_TRACE(name);
    const std::string path = shipped(std::string(name) + ".yaml");
    GripperModel g;
    ASSERT_NO_THROW(g = load_gripper(path));
    EXPECT_EQ(g.name, name);
    EXPECT_EQ(g.yaml_text, read_text(path));
    EXPECT_GE(g.fingers.size(), 2u);
    EXPECT_GT(g.reach(), 0.05);
    EXPECT_LT(g.reach(), 0.5);
    // Palm: z in [-height, 0], centred in x/y.
    EXPECT_NEAR(g.palm.center.x(), 0, kTol);
    EXPECT_NEAR(g.palm.center.y(), 0, kTol);
    EXPECT_NEAR(g.palm.center.z(), -0.5 * g.palm.size.z(), kTol);
    for (const Finger& f : g.fingers) {
      EXPECT_NEAR(f.closing.norm(), 1, kTol);
      EXPECT_NEAR(f.closing.z(), 0, kTol);
      EXPECT_GT(f.travel, 0);
      EXPECT_GE(f.pad_center.z() - 0.5 * f.pad_height, -kTol);  // pad in front of the palm face
      EXPECT_NEAR(f.pad_center.z(), f.length - 0.5 * f.pad_height, kTol);
      EXPECT_GT(f.link_width, 0);
    }
    // Finger 1 defines the wrist x axis.
    EXPECT_NEAR((g.fingers[0].closing - Eigen::Vector3d::UnitX()).norm(), 0, kTol);
    // The TCP lies within the pads' height range.
    const Finger& f = g.fingers[0];
    EXPECT_GE(g.tcp_offset, f.pad_center.z() - 0.5 * f.pad_height);
    EXPECT_LE(g.tcp_offset, f.pad_center.z() + 0.5 * f.pad_height);
  }
}

TEST(GripperShipped, Robotiq2f85) {
  const GripperModel g = load_gripper(shipped("robotiq-2f85.yaml"));
  EXPECT_EQ(g.kind, "parallel");
  EXPECT_EQ(g.closing, Closing::Symmetric);
  ASSERT_EQ(g.fingers.size(), 2u);
  const Finger &f1 = g.fingers[0], &f2 = g.fingers[1];
  EXPECT_NEAR((f1.closing - Eigen::Vector3d(1, 0, 0)).norm(), 0, kTol);
  EXPECT_NEAR((f2.closing - Eigen::Vector3d(-1, 0, 0)).norm(), 0, kTol);
  // Finger 1 on the -x side, pad faces 85 mm apart when open.
  EXPECT_NEAR(f1.pad_center.x(), -0.0425, kTol);
  EXPECT_NEAR(f2.pad_center.x(), 0.0425, kTol);
  EXPECT_NEAR((f2.pad_center - f1.pad_center).norm(), 0.085, kTol);
  EXPECT_NEAR(f1.travel, 0.0425, kTol);
  EXPECT_NEAR(f2.travel, 0.0425, kTol);
  // Closed: the faces meet at x = 0.
  EXPECT_NEAR((f1.pad_center + f1.travel * f1.closing - (f2.pad_center + f2.travel * f2.closing)).norm(), 0,
              kTol);
  EXPECT_NEAR(f1.pad_width, 0.022, kTol);
  EXPECT_NEAR(f1.pad_height, 0.0375, kTol);
  EXPECT_NEAR(f1.pad_thickness, 0.008, kTol);
  EXPECT_NEAR(f1.length, 0.0594, kTol);
  EXPECT_NEAR(f1.pad_center.z(), 0.0594 - 0.01875, kTol);
  EXPECT_NEAR(f1.pad_center.y(), 0, kTol);
  EXPECT_NEAR(g.tcp_offset, 0.055, kTol);
  EXPECT_NEAR((g.palm.size - Eigen::Vector3d(0.0848, 0.075, 0.094)).norm(), 0, kTol);
}

TEST(GripperShipped, FrankaHand) {
  const GripperModel g = load_gripper(shipped("franka-hand.yaml"));
  ASSERT_EQ(g.fingers.size(), 2u);
  EXPECT_EQ(g.closing, Closing::Symmetric);
  EXPECT_NEAR(g.fingers[1].pad_center.x() - g.fingers[0].pad_center.x(), 0.08, kTol);
  EXPECT_NEAR(g.fingers[0].travel, 0.04, kTol);
  EXPECT_NEAR(g.fingers[1].travel, 0.04, kTol);
  EXPECT_NEAR((g.fingers[1].closing - Eigen::Vector3d(-1, 0, 0)).norm(), 0, kTol);
  // Pad centre = Franka's documented TCP (0.1034 m from the flange, palm face at 0.066).
  EXPECT_NEAR(g.fingers[0].pad_center.z(), g.tcp_offset, 2e-4);
}

TEST(GripperShipped, Radial3f) {
  const GripperModel g = load_gripper(shipped("radial-3f.yaml"));
  EXPECT_EQ(g.kind, "radial");
  EXPECT_EQ(g.closing, Closing::Independent);
  ASSERT_EQ(g.fingers.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const Finger& f = g.fingers[i];
    SCOPED_TRACE(i);
    EXPECT_NEAR(f.closing.z(), 0, kTol);  // orthogonal to the approach axis
    EXPECT_NEAR(f.closing.norm(), 1, kTol);
    // Pointing toward the z axis: the closing direction is -(pad centre's xy) / |xy|.
    const Eigen::Vector3d radial(f.pad_center.x(), f.pad_center.y(), 0);
    EXPECT_NEAR(radial.norm(), 0.06, kTol);
    EXPECT_NEAR((f.closing + radial.normalized()).norm(), 0, 1e-12);
    EXPECT_NEAR(f.travel, 0.06 - 0.012, kTol);
    for (std::size_t j = i + 1; j < 3; ++j)  // 120 degrees apart
      EXPECT_NEAR(f.closing.dot(g.fingers[j].closing), std::cos(2 * std::numbers::pi / 3), 1e-12);
  }
  EXPECT_NEAR(g.fingers[0].pad_center.x(), -0.06, kTol);
  EXPECT_NEAR(g.fingers[0].pad_center.y(), 0, kTol);
  // Finger 2 at 120 degrees: closes along (cos 120, sin 120, 0).
  EXPECT_NEAR(g.fingers[1].closing.x(), -0.5, 1e-12);
  EXPECT_NEAR(g.fingers[1].closing.y(), std::sqrt(3.0) / 2, 1e-12);
}

// ---------------------------------------------------------------- geometry of each kind

TEST(GripperParallel, GeometryAndDefaults) {
  const GripperModel g = parse_gripper(kParallel, "p.yaml");
  EXPECT_EQ(g.name, "test-parallel");
  EXPECT_EQ(g.yaml_text, kParallel);
  ASSERT_EQ(g.fingers.size(), 2u);
  EXPECT_NEAR(g.fingers[0].link_width, 0.022, kTol);  // default: pad width
  EXPECT_NEAR(g.fingers[0].length, 0.06, kTol);
  // Defaults: min_aperture 0, closing symmetric, tcp_offset = pad centre height.
  std::string minimal = edit(edit(edit(kParallel, "min_aperture: 0.0\n", ""), "closing: symmetric\n", ""),
                             "tcp_offset: 0.05\n", "");
  const GripperModel d = parse_gripper(minimal, "p.yaml");
  EXPECT_EQ(d.closing, Closing::Symmetric);
  EXPECT_NEAR(d.fingers[0].travel, 0.0425, kTol);
  EXPECT_NEAR(d.tcp_offset, 0.06 - 0.01875, kTol);
  const GripperModel i =
      parse_gripper(edit(kParallel, "closing: symmetric", "closing: independent"), "p.yaml");
  EXPECT_EQ(i.closing, Closing::Independent);
  const GripperModel m = parse_gripper(edit(kParallel, "min_aperture: 0.0", "min_aperture: 0.025"), "p.yaml");
  EXPECT_NEAR(m.fingers[0].travel, 0.03, kTol);
  EXPECT_NEAR(m.fingers[1].pad_center.x(), 0.0425, kTol);  // open position unchanged
}

TEST(GripperRadial, AnglesAndTwoFingers) {
  const GripperModel two = parse_gripper(edit(kRadial, "finger_count: 3", "finger_count: 2"), "r.yaml");
  ASSERT_EQ(two.fingers.size(), 2u);
  EXPECT_NEAR((two.fingers[1].closing + two.fingers[0].closing).norm(), 0, 1e-12);  // opposed
  EXPECT_NEAR(two.fingers[1].pad_center.x(), 0.06, 1e-12);

  const GripperModel g =
      parse_gripper(edit(kRadial, "finger_count: 3\n", "finger_count: 3\nangles: [0, 1.5, 3.5]\n"), "r.yaml");
  ASSERT_EQ(g.fingers.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const double theta = std::vector<double>{0, 1.5, 3.5}[k];
    EXPECT_NEAR(g.fingers[k].closing.x(), std::cos(theta), 1e-12);
    EXPECT_NEAR(g.fingers[k].closing.y(), std::sin(theta), 1e-12);
    EXPECT_NEAR(g.fingers[k].pad_center.x(), -0.06 * std::cos(theta), 1e-12);
    EXPECT_NEAR(g.fingers[k].pad_center.y(), -0.06 * std::sin(theta), 1e-12);
    EXPECT_NEAR(g.fingers[k].pad_center.z(), 0.075 - 0.022, 1e-12);
  }
}

TEST(GripperCustom, DirectionNormalisationAndDerivedLength) {
  const std::string yaml = edit(edit(kCustom, "base: [0.05, 0, 0.1]", "base: [0.03, -0.04, 0.05]"),
                                "direction: [-1, 0, 0]", "direction: [-3, 4, 0]");
  const GripperModel g = parse_gripper(yaml, "c.yaml");
  EXPECT_EQ(g.kind, "custom");
  EXPECT_EQ(g.closing, Closing::Independent);
  ASSERT_EQ(g.fingers.size(), 2u);
  EXPECT_NEAR((g.fingers[0].closing - Eigen::Vector3d(1, 0, 0)).norm(), 0, kTol);
  EXPECT_NEAR((g.fingers[1].closing - Eigen::Vector3d(-0.6, 0.8, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((g.fingers[1].pad_center - Eigen::Vector3d(0.03, -0.04, 0.05)).norm(), 0, kTol);
  EXPECT_NEAR(g.fingers[0].length, 0.1 + 0.02, kTol);  // base z + pad height / 2
  EXPECT_NEAR(g.fingers[1].length, 0.05 + 0.02, kTol);
  EXPECT_NEAR(g.fingers[1].travel, 0.03, kTol);
  EXPECT_NEAR(g.fingers[1].link_width, 0.02, kTol);
  // A tiny out-of-plane component below the tolerance is accepted and removed.
  const GripperModel t =
      parse_gripper(edit(kCustom, "direction: [-1, 0, 0]", "direction: [-1, 0, 1e-8]"), "c.yaml");
  EXPECT_EQ(t.fingers[1].closing.z(), 0.0);
  EXPECT_NEAR(t.fingers[1].closing.norm(), 1, kTol);
  // An explicit finger_length and link_width are kept.
  const GripperModel l =
      parse_gripper(edit(kCustom, "    travel: 0.03\n",
                         "    travel: 0.03\n    finger_length: 0.15\n    link_width: 0.03\n"),
                    "c.yaml");
  EXPECT_NEAR(l.fingers[0].length, 0.15, kTol);
  EXPECT_NEAR(l.fingers[0].link_width, 0.03, kTol);
  EXPECT_NEAR(l.fingers[1].length, 0.12, kTol);
}

// ---------------------------------------------------------------- reach

TEST(GripperReach, RobotiqPalmCorner) {
  // The farthest point is a palm corner: (0.0848/2, 0.075/2, -0.094).
  const GripperModel g = load_gripper(shipped("robotiq-2f85.yaml"));
  const double palm_corner = std::sqrt(0.0424 * 0.0424 + 0.0375 * 0.0375 + 0.094 * 0.094);
  EXPECT_NEAR(g.reach(), palm_corner, 1e-12);
}

TEST(GripperReach, FingerCorner) {
  // Palm corner: |(0.01, 0.01, -0.01)| = 0.0173. Finger 1's pad, swept over its travel:
  // x in [-0.05 - 0.01, -0.05 + 0.03], y in [-0.01, 0.01], z in [0.08, 0.12] -> (-0.06, 0.01, 0.12).
  const GripperModel g = parse_gripper(kCustom, "c.yaml");
  EXPECT_NEAR(g.reach(), std::sqrt(0.06 * 0.06 + 0.01 * 0.01 + 0.12 * 0.12), 1e-12);
  // A finger with a wide link: the link's corner (-0.06, 0.1, 0.08) is the farthest.
  const GripperModel w =
      parse_gripper(edit(kCustom, "    travel: 0.03\n", "    travel: 0.03\n    link_width: 0.2\n"), "c.yaml");
  EXPECT_NEAR(w.reach(), std::sqrt(0.06 * 0.06 + 0.1 * 0.1 + 0.08 * 0.08), 1e-12);
  // The sweep counts: a travel longer than the pad's offset moves the far corner to the +x side.
  // (Finger 2 moves down, out of finger 1's path: z in [0.03, 0.07].)
  const GripperModel s = parse_gripper(edit(edit(kCustom, "    travel: 0.03\n", "    travel: 0.15\n"),
                                            "base: [0.05, 0, 0.1]", "base: [0.05, 0, 0.05]"),
                                       "c.yaml");
  EXPECT_NEAR(s.reach(), std::sqrt(0.1 * 0.1 + 0.01 * 0.01 + 0.12 * 0.12), 1e-12);
}

// ---------------------------------------------------------------- validation

TEST(GripperValidation, ValidBasesParse) {
  EXPECT_NO_THROW(parse_gripper(kParallel, "p.yaml"));
  EXPECT_NO_THROW(parse_gripper(kRadial, "r.yaml"));
  EXPECT_NO_THROW(parse_gripper(kCustom, "c.yaml"));
}

TEST(GripperValidation, UnknownKeys) {
  expect_error(edit(kParallel, "  width: 0.022", "  widht: 0.022"), {"unknown key 'pad.widht'"});
  expect_error(edit(kParallel, "  depth: 0.07", "  dept: 0.07"), {"unknown key 'palm.dept'"});
  expect_error(kParallel + "colour: red\n", {"unknown key 'colour'"});
  expect_error(edit(kCustom, "  - base: [0.05, 0, 0.1]", "  - bse: [0.05, 0, 0.1]"),
               {"unknown key 'fingers[1].bse'"});
  expect_error(edit(kCustom, "travel: 0.03\n    pad: {width: 0.02,", "travel: 0.03\n    pad: {wide: 0.02,"),
               {"unknown key 'fingers[0].pad.wide'"});
  // A field of another kind says so.
  expect_error(kParallel + "open_radius: 0.05\n", {"unknown key 'open_radius'", "kind 'parallel'"});
  expect_error(kRadial + "max_aperture: 0.05\n", {"unknown key 'max_aperture'", "kind 'radial'"});
  // Duplicates are errors too (YAML parsers silently keep one).
  expect_error(kParallel + "max_aperture: 0.05\n", {"duplicate key 'max_aperture'"});
}

TEST(GripperValidation, MissingFields) {
  expect_error(edit(kParallel, "max_aperture: 0.085\n", ""), {"missing required field 'max_aperture'"});
  expect_error(edit(kParallel, "  thickness: 0.008\n", ""), {"missing required field 'pad.thickness'"});
  expect_error(edit(kParallel, "name: test-parallel\n", ""), {"missing required field 'name'"});
  expect_error(edit(kParallel, "kind: parallel\n", ""), {"missing required field 'kind'"});
  expect_error(edit(kParallel, "finger_length: 0.06\n", ""), {"missing required field 'finger_length'"});
  expect_error(edit(kParallel, "palm:\n  width: 0.08\n  depth: 0.07\n  height: 0.09\n", ""),
               {"missing required field 'palm'"});
  expect_error(edit(kRadial, "open_radius: 0.06\n", ""), {"missing required field 'open_radius'"});
  expect_error(edit(kRadial, "finger_count: 3\n", ""), {"missing required field 'finger_count'"});
  expect_error(edit(kCustom, "    travel: 0.03\n", ""), {"missing required field 'fingers[0].travel'"});
  expect_error(edit(kCustom, "    direction: [-1, 0, 0]\n", ""),
               {"missing required field 'fingers[1].direction'"});
}

TEST(GripperValidation, WrongTypes) {
  expect_error(edit(kParallel, "max_aperture: 0.085", "max_aperture: abc"),
               {"field 'max_aperture': expected a number, got 'abc'"});
  expect_error(edit(kParallel, "max_aperture: 0.085", "max_aperture: [0.085]"),
               {"field 'max_aperture': expected a number, got a list"});
  expect_error(edit(kParallel, "max_aperture: 0.085", "max_aperture:"),
               {"field 'max_aperture': expected a number"});
  expect_error(edit(kParallel, "  height: 0.0375", "  height: true"),
               {"field 'pad.height': expected a number, got 'true'"});
  expect_error(edit(kParallel, "pad:\n  width: 0.022\n  height: 0.0375\n  thickness: 0.008\n", "pad: 5\n"),
               {"field 'pad': expected a map, got '5'"});
  expect_error(edit(kParallel, "name: test-parallel", "name: [a, b]"),
               {"field 'name': expected a string, got a list"});
  expect_error(edit(kParallel, "name: test-parallel", "name: ''"), {"field 'name': must not be empty"});
  expect_error(edit(kParallel, "kind: parallel", "kind: suction"), {"field 'kind'", "'suction'"});
  expect_error(edit(kParallel, "closing: symmetric", "closing: sym"), {"field 'closing'", "'sym'"});
  expect_error(edit(kRadial, "finger_count: 3", "finger_count: 2.5"),
               {"field 'finger_count': expected an integer, got '2.5'"});
  expect_error(edit(kRadial, "finger_count: 3", "finger_count: three"),
               {"field 'finger_count': expected a number"});
  expect_error(edit(kRadial, "finger_count: 3\n", "finger_count: 3\nangles: 0\n"),
               {"field 'angles': expected a list"});
  expect_error(edit(kRadial, "finger_count: 3\n", "finger_count: 3\nangles: [0, x, 2]\n"),
               {"field 'angles[1]': expected a number, got 'x'"});
  expect_error(edit(kCustom, "base: [-0.05, 0, 0.1]", "base: [-0.05, 0]"),
               {"field 'fingers[0].base': expected a list of 3 numbers"});
  expect_error(edit(kCustom, "base: [-0.05, 0, 0.1]", "base: [-0.05, zero, 0.1]"),
               {"field 'fingers[0].base[1]': expected a number, got 'zero'"});
  expect_error("name: c\nkind: custom\npalm: {width: 0.1, depth: 0.1, height: 0.1}\nfingers: 2\n",
               {"field 'fingers': expected a list of fingers, got '2'"});
  expect_error(edit(kCustom, "  - base: [-0.05, 0, 0.1]\n", "  - 7\n  - base: [-0.05, 0, 0.1]\n"),
               {"field 'fingers[0]': expected a map, got '7'"});
}

TEST(GripperValidation, BadNumbers) {
  expect_error(edit(kParallel, "  width: 0.022", "  width: -0.01"),
               {"field 'pad.width': must be > 0, got -0.01"});
  expect_error(edit(kParallel, "  height: 0.09", "  height: 0"), {"field 'palm.height': must be > 0, got 0"});
  expect_error(edit(kParallel, "max_aperture: 0.085", "max_aperture: .nan"),
               {"field 'max_aperture': must be a finite number, got nan"});
  expect_error(edit(kParallel, "finger_length: 0.06", "finger_length: .inf"),
               {"field 'finger_length': must be a finite number, got inf"});
  expect_error(edit(kParallel, "  thickness: 0.008", "  thickness: -.Inf"),
               {"field 'pad.thickness': must be a finite"});
  expect_error(edit(kParallel, "tcp_offset: 0.05", "tcp_offset: -0.1"),
               {"field 'tcp_offset': must be >= 0, got -0.1"});
  expect_error(edit(kParallel, "min_aperture: 0.0", "min_aperture: -0.001"),
               {"field 'min_aperture': must be >= 0"});
  expect_error(edit(kCustom, "    travel: 0.03\n", "    travel: 0\n"),
               {"field 'fingers[0].travel': must be > 0, got 0"});
  expect_error(edit(kRadial, "closed_radius: 0.012", "closed_radius: -0.012"),
               {"field 'closed_radius': must be >= 0"});
  // Absurd sizes (millimetres written as metres).
  expect_error(edit(kParallel, "max_aperture: 0.085", "max_aperture: 85"),
               {"field 'max_aperture': must be <= 1 m", "got 85"});
  expect_error(edit(kParallel, "  width: 0.08", "  width: 80"), {"field 'palm.width': must be <= 1 m"});
  expect_error(edit(kCustom, "base: [-0.05, 0, 0.1]", "base: [-50, 0, 0.1]"),
               {"field 'fingers[0].base'", "within"});
}

TEST(GripperValidation, ImpossibleGeometry) {
  expect_error(edit(kParallel, "min_aperture: 0.0", "min_aperture: 0.085"),
               {"field 'min_aperture': must be < max_aperture (0.085), got 0.085"});
  expect_error(edit(kParallel, "min_aperture: 0.0", "min_aperture: 0.09"), {"field 'min_aperture'"});
  expect_error(edit(kParallel, "finger_length: 0.06", "finger_length: 0.03"),
               {"field 'finger_length': must be >= pad.height (0.0375)"});
  expect_error(edit(kRadial, "finger_count: 3", "finger_count: 1"),
               {"field 'finger_count': must be between 2"});
  expect_error(edit(kRadial, "finger_count: 3\n", "finger_count: 3\nangles: [0, 2]\n"),
               {"field 'angles': expected 3 angles", "got 2"});
  expect_error(edit(kRadial, "finger_count: 3\n", "finger_count: 3\nangles: [0.5, 2, 4]\n"),
               {"field 'angles[0]': must be 0"});
  expect_error(edit(kRadial, "closed_radius: 0.012", "closed_radius: 0.06"),
               {"field 'closed_radius': must be < open_radius (0.06), got 0.06"});
  expect_error(kRadial + "closing: symmetric\n", {"field 'closing'", "independent"});
  EXPECT_NO_THROW(parse_gripper(kRadial + "closing: independent\n", "r.yaml"));
  // Symmetric custom jaws: two opposed fingers with equal travel.
  EXPECT_NO_THROW(parse_gripper(edit(kCustom, "fingers:\n", "closing: symmetric\nfingers:\n"), "c.yaml"));
  expect_error(edit(edit(kCustom, "fingers:\n", "closing: symmetric\nfingers:\n"), "direction: [-1, 0, 0]",
                    "direction: [-1, 1, 0]"),
               {"field 'closing'", "symmetric"});
  // Custom fingers.
  expect_error(edit(kCustom, "direction: [-1, 0, 0]", "direction: [0, 0, 0]"),
               {"field 'fingers[1].direction': must be a non-zero"});
  expect_error(edit(kCustom, "direction: [-1, 0, 0]", "direction: [-1, 0, 0.1]"),
               {"field 'fingers[1].direction': must be orthogonal to the approach axis z"});
  expect_error(edit(kCustom, "direction: [2, 0, 0]", "direction: [0, 1, 0]"),
               {"field 'fingers[0].direction'", "+x"});
  expect_error(edit(kCustom, "base: [-0.05, 0, 0.1]", "base: [-0.05, 0, 0.01]"),
               {"field 'fingers[0].base'", "behind the palm face"});
  expect_error(edit(kCustom, "    travel: 0.03\n", "    travel: 0.03\n    finger_length: 0.1\n"),
               {"field 'fingers[0].finger_length': must be >= base z + pad.height/2 (0.12"});
  expect_error(edit(kCustom,
                    "  - base: [0.05, 0, 0.1]\n    direction: [-1, 0, 0]\n    travel: 0.03\n    pad: {width: "
                    "0.02, height: 0.04, thickness: 0.01}\n",
                    ""),
               {"field 'fingers': expected between 2 and"});
}

TEST(GripperValidation, OverlappingPads) {
  // Custom: both pads travel 55 mm from -+50 mm: they overlap by 10 mm when closed.
  expect_error(edit(edit(kCustom, "    travel: 0.03\n", "    travel: 0.055\n"), "    travel: 0.03\n",
                    "    travel: 0.055\n"),
               {"field 'fingers'", "fingers 1 and 2 overlap in the closed position"});
  // 60 mm each: the closed pads only touch, back to back, but they pass through each other on the way.
  expect_error(edit(edit(kCustom, "    travel: 0.03\n", "    travel: 0.06\n"), "    travel: 0.03\n",
                    "    travel: 0.06\n"),
               {"field 'fingers'", "fingers 1 and 2 overlap while closing"});
  // Custom: two pads at the same place when open.
  expect_error(edit(kCustom, "base: [0.05, 0, 0.1]\n    direction: [-1, 0, 0]",
                    "base: [-0.05, 0, 0.1]\n    direction: [1, 0, 0]"),
               {"field 'fingers'", "overlap in the open position"});
  // Pads that only touch when closed are fine (parallel jaws with min_aperture 0).
  EXPECT_NO_THROW(parse_gripper(edit(edit(kCustom, "    travel: 0.03\n", "    travel: 0.05\n"),
                                     "    travel: 0.03\n", "    travel: 0.05\n"),
                                "c.yaml"));
  // Radial: three 20 mm pads cannot meet at a 1 mm radius (they fit down to 10 / tan 60 = 5.8 mm).
  expect_error(edit(kRadial, "closed_radius: 0.012", "closed_radius: 0.001"),
               {"field 'closed_radius'", "overlap in the closed position"});
  EXPECT_NO_THROW(parse_gripper(edit(kRadial, "closed_radius: 0.012", "closed_radius: 0.006"), "r.yaml"));
  // Radial with explicit angles: two fingers too close together.
  expect_error(edit(kRadial, "finger_count: 3\n", "finger_count: 3\nangles: [0, 0.1, 3]\n"),
               {"field 'angles'", "fingers 1 and 2 overlap"});
  // Pads at different heights do not overlap.
  EXPECT_NO_THROW(parse_gripper(edit(edit(edit(kCustom, "    travel: 0.03\n", "    travel: 0.06\n"),
                                          "    travel: 0.03\n", "    travel: 0.06\n"),
                                     "base: [0.05, 0, 0.1]", "base: [0.05, 0, 0.05]"),
                                "c.yaml"));
}

TEST(GripperValidation, SyntaxAndStructure) {
  expect_error("name: x\nkind: parallel\npalm: [1, 2\nmax_aperture: 3\n", {"YAML syntax error at line 4"});
  expect_error("name: x\n kind: parallel\n", {"YAML syntax error at line 2"});
  expect_error("", {"empty"});
  expect_error("- 1\n- 2\n", {"expected a map", "got a list"});
  expect_error("just text\n", {"expected a map", "got 'just text'"});
}

// Inputs found by the fuzz target tests/fuzz/fuzz_gripper.cpp.
TEST(GripperValidation, FuzzFindings) {
  // A key with a line break (or another control character) keeps the message on one line.
  expect_error(kParallel + "\"col\\nour\\x01\": red\n", {"unknown key 'col\\x0aour\\x01'"});
  // A huge direction is normalised like any other (its squared norm overflows).
  const GripperModel g =
      parse_gripper(edit(kCustom, "direction: [-1, 0, 0]", "direction: [-1e200, 0, 0]"), "c.yaml");
  EXPECT_EQ(g.fingers[1].closing, Eigen::Vector3d(-1, 0, 0));
  expect_error(edit(kCustom, "direction: [-1, 0, 0]", "direction: [-1e200, 0, 1e200]"),
               {"field 'fingers[1].direction': must be orthogonal to the approach axis z"});
  // A pad thinner than the 1e-9 m tolerance, just behind the palm face: inside the palm.
  expect_error(edit(edit(kCustom, "base: [-0.05, 0, 0.1]", "base: [-0.05, 0, -5e-10]"),
                    "pad: {width: 0.02, height: 0.04, thickness: 0.01}\n  - base",
                    "pad: {width: 0.02, height: 1e-12, thickness: 0.01}\n  - base"),
               {"field 'fingers[0].base': the pad's upper edge", "must lie in front of the palm face"});
}

TEST(GripperValidation, ErrorsNameTheLine) {
  const std::string msg =
      error_of([&] { parse_gripper(edit(kParallel, "  width: 0.022", "  widht: 0.022"), "x.yaml"); });
  EXPECT_NE(msg.find("(line 13)"), std::string::npos) << msg;
}

TEST(GripperLoad, MissingFile) {
  const std::string msg = error_of([] { load_gripper("no/such/gripper.yaml"); });
  EXPECT_EQ(msg, "cannot open 'no/such/gripper.yaml': No such file or directory");
  const std::string dir = error_of([] { load_gripper(GRASPMAP_SOURCE_DIR "/grippers"); });
  EXPECT_NE(dir.find("cannot open"), std::string::npos) << dir;
}

TEST(GripperLoad, FixtureFilesNameThePath) {
  struct Case {
    const char* file;
    const char* expected;
  };
  for (const Case& c : {Case{"bad-unknown-key.yaml", "unknown key 'pad.widht' (line 9)"},
                        Case{"bad-syntax.yaml", "YAML syntax error at line 6"},
                        Case{"bad-type.yaml", "field 'max_aperture': expected a number, got 'abc'"},
                        Case{"bad-overlap.yaml", "field 'closed_radius'"}}) {
    const std::string path = fixture(c.file);
    const std::string msg = error_of([&] { load_gripper(path); });
    SCOPED_TRACE(msg);
    EXPECT_EQ(msg.rfind(path + ": ", 0), 0u);
    EXPECT_NE(msg.find(c.expected), std::string::npos);
  }
}

}  // namespace
}  // namespace graspmap
