// The design file (docs/design.md): what it builds, and every error before any map is computed.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "design_files.hpp"
#include "graspmap/design.hpp"
#include "graspmap/error.hpp"

namespace graspmap::test {
namespace {

const std::string kObjects = "objects: [objects/box.xyz]\n";

TEST(DesignFile, ListedGrippersAndAProductSweep) {
  TempDir dir;
  write_design_objects(dir);
  const std::string path =
      dir.write("study.yaml",
                "grippers: [franka-hand, radial-3f]\n"
                "base: robotiq-2f85\n"
                "sweep:\n  max_aperture: [0.06, 0.11]\n  finger_length: [0.05, 0.07, 0.09]\n"
                "objects:\n  - {path: objects/box.xyz, support: none, mass: 0.3}\n  - objects/cyl*.xyz\n"
                "map: {resolution: 0.01, orientations: 88, points: 1234, friction: 0.7}\n"
                "metrics: {grade: 0.4, k: 3, top: 7}\n");
  const DesignStudy s = load_design(path, shipped());
  ASSERT_EQ(s.designs.size(), 2u + 6u);
  EXPECT_EQ(s.designs[0].name, "franka-hand");
  EXPECT_EQ(s.designs[1].name, "radial-3f");
  // Product, the last key fastest.
  EXPECT_EQ(s.designs[2].name, "robotiq-2f85 max_aperture=0.06 finger_length=0.05");
  EXPECT_EQ(s.designs[3].name, "robotiq-2f85 max_aperture=0.06 finger_length=0.07");
  EXPECT_EQ(s.designs[7].name, "robotiq-2f85 max_aperture=0.11 finger_length=0.09");
  EXPECT_EQ(s.designs[7].swept.at("max_aperture"), 0.11);
  // The swept values reach the model: the open pads are max_aperture apart, the fingers as long.
  const GripperModel& g = s.designs[7].gripper;
  EXPECT_NEAR(g.fingers[1].pad_center.x() - g.fingers[0].pad_center.x(), 0.11, 1e-12);
  EXPECT_DOUBLE_EQ(g.fingers[0].length, 0.09);
  EXPECT_EQ(g.name, s.designs[7].name);
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].name, "objects/box.xyz");
  EXPECT_EQ(s.objects[0].support.mode, SupportMode::None);
  EXPECT_EQ(s.objects[0].mass, 0.3);
  EXPECT_EQ(s.objects[1].name, "objects/cylinder.xyz");
  EXPECT_EQ(s.objects[1].support.mode, SupportMode::Auto);
  EXPECT_EQ(s.objects[1].file_hash.size(), 16u);
  EXPECT_EQ(s.map.resolution, 0.01);
  EXPECT_EQ(s.map.orientations, 88);
  EXPECT_EQ(s.map.measures.friction, 0.7);
  EXPECT_EQ(s.sampling.point_count, 1234);
  EXPECT_EQ(s.metrics.grade, 0.4);
  EXPECT_EQ(s.metrics.k, 3);
  EXPECT_EQ(s.metrics.top, 7);
}

TEST(DesignFile, ZipPairsTheListsAndDefaultsAreDocumented) {
  TempDir dir;
  write_design_objects(dir);
  const std::string path = dir.write("study.yaml",
                                     "base: robotiq-2f85\ncombine: zip\n"
                                     "sweep:\n  max_aperture: [0.06, 0.11]\n  pad.width: [0.015, 0.03]\n" +
                                         kObjects);
  const DesignStudy s = load_design(path, shipped());
  ASSERT_EQ(s.designs.size(), 2u);
  EXPECT_EQ(s.designs[1].name, "robotiq-2f85 max_aperture=0.11 pad.width=0.03");
  EXPECT_DOUBLE_EQ(s.designs[1].gripper.fingers[0].pad_width, 0.03);
  const MapParams defaults;
  EXPECT_EQ(s.map.resolution, defaults.resolution);
  EXPECT_EQ(s.map.orientations, defaults.orientations);
  const DesignMetricParams metric_defaults;
  EXPECT_EQ(s.metrics.grade, metric_defaults.grade);
  EXPECT_EQ(s.metrics.k, metric_defaults.k);
  // A base without a sweep is one design; a gripper file relative to the design file works.
  std::filesystem::copy_file(source_gripper_dir() + "/franka-hand.yaml", dir.file("hand.yaml"));
  const std::string one = dir.write("one.yaml", "base: hand.yaml\n" + kObjects);
  EXPECT_EQ(load_design(one, shipped()).designs.size(), 1u);
}

TEST(DesignFile, UnknownFieldsAreRefused) {
  TempDir dir;
  expect_field_error(
      design_error(dir, "grippers: [robotiq-2f85]\n" + kObjects + "colour: red\n"), "'colour'",
      "unknown key 'colour' (expected grippers, base, sweep, combine, objects, map, metrics, physics)");
  expect_field_error(design_error(dir, "grippers: [robotiq-2f85]\n" + kObjects + "map: {resolutoin: 0.01}\n"),
                     "'map.resolutoin'", "unknown key");
  expect_field_error(
      design_error(dir, "grippers: [robotiq-2f85]\nobjects: [{path: objects/box.xyz, weight: 1}]\n"),
      "'objects[0].weight'", "unknown key");
  expect_field_error(design_error(dir, "grippers: [robotiq-2f85]\n" + kObjects + "metrics: {kk: 3}\n"),
                     "'metrics.kk'", "unknown key");
  // A sweep over a field the gripper kind does not have.
  expect_field_error(design_error(dir, "base: robotiq-2f85\nsweep: {open_radius: [0.05]}\n" + kObjects),
                     "'sweep'", "unknown key 'open_radius'");
}

TEST(DesignFile, EmptySweepsAndListsAreRefused) {
  TempDir dir;
  expect_field_error(design_error(dir, "base: robotiq-2f85\nsweep:\n  max_aperture: []\n" + kObjects),
                     "'sweep.max_aperture'", "empty sweep");
  expect_field_error(design_error(dir, "grippers: []\n" + kObjects), "'grippers'", "empty list");
  expect_field_error(design_error(dir, "base: robotiq-2f85\nsweep: {max_aperture: [0.05, x]}\n" + kObjects),
                     "'sweep.max_aperture[1]'", "expected a number");
  expect_field_error(
      design_error(
          dir,
          "base: robotiq-2f85\ncombine: zip\nsweep: {max_aperture: [0.05, 0.06], finger_length: [0.05]}\n" +
              kObjects),
      "'combine'", "zip needs sweep lists of one length");
  expect_field_error(design_error(dir, "sweep: {max_aperture: [0.05]}\n" + kObjects), "'sweep'",
                     "needs a 'base'");
  expect_field_error(design_error(dir, kObjects), "bad.yaml", "missing 'grippers'");
}

TEST(DesignFile, ASweepValueThatMakesAnInvalidGripperIsNamed) {
  TempDir dir;
  const std::string m =
      design_error(dir, "base: robotiq-2f85\nsweep:\n  max_aperture: [0.085, 2]\n" + kObjects);
  expect_field_error(m, "'sweep.max_aperture[1]'", "2 makes an invalid gripper");
  EXPECT_NE(m.find("(line 3)"), std::string::npos) << m;
  // finger_length shorter than the pad.
  expect_field_error(design_error(dir, "base: robotiq-2f85\nsweep: {finger_length: [0.01]}\n" + kObjects),
                     "'sweep.finger_length[0]'", "must be >= pad.height");
  expect_field_error(design_error(dir, "grippers: [no-such-gripper]\n" + kObjects), "'grippers[0]'",
                     "neither a gripper file nor a shipped gripper");
}

TEST(DesignFile, MissingObjectsAreRefused) {
  TempDir dir;
  expect_field_error(design_error(dir, "grippers: [robotiq-2f85]\nobjects: [objects/mug.ply]\n"),
                     "'objects[0]'", "no such file");
  expect_field_error(design_error(dir, "grippers: [robotiq-2f85]\nobjects: [{path: 'objects/*.obj'}]\n"),
                     "'objects[0].path'", "no file matches");
  expect_field_error(design_error(dir, "grippers: [robotiq-2f85]\nobjects: []\n"), "'objects'", "no objects");
  expect_field_error(design_error(dir, "grippers: [robotiq-2f85]\n"), "'objects'", "missing required field");
  expect_field_error(
      design_error(dir, "grippers: [robotiq-2f85]\nobjects: [objects/box.xyz, objects/*.xyz]\n"),
      "'objects[1]'", "listed twice");
}

TEST(DesignFile, SettingsOutOfRangeAreRefused) {
  TempDir dir;
  const std::string g = "grippers: [robotiq-2f85]\n";
  expect_field_error(design_error(dir, g + kObjects + "map: {resolution: 0}\n"), "'map.resolution'",
                     "must be within (0, 1], got 0");
  expect_field_error(design_error(dir, g + kObjects + "map: {orientations: 100}\n"), "'map.orientations'",
                     "must be a grid size: 72");
  expect_field_error(design_error(dir, g + kObjects + "map: {orientations: 72.5}\n"), "'map.orientations'",
                     "expected an integer");
  expect_field_error(design_error(dir, g + kObjects + "map: {method: spiral}\n"), "'map.method'",
                     "expected 'surface' or 'volume'");
  expect_field_error(design_error(dir, g + kObjects + "metrics: {grade: 1.5}\n"), "'metrics.grade'",
                     "within [0, 1]");
  expect_field_error(design_error(dir, g + kObjects + "metrics: {k: 0}\n"), "'metrics.k'", ">= 1");
  expect_field_error(design_error(dir, g + "objects: [{path: objects/box.xyz, support: table}]\n"),
                     "'objects[0].support'", "expected auto, none, z=H");
  expect_field_error(design_error(dir, g + "objects: [{path: objects/box.xyz, mass: -1}]\n"),
                     "'objects[0].mass'", "must be > 0");
  expect_field_error(design_error(dir, "grippers: [robotiq-2f85, robotiq-2f85]\n" + kObjects), "bad.yaml",
                     "two designs are named 'robotiq-2f85'");
  expect_field_error(design_error(dir, "grippers: [robotiq-2f85\n"), "bad.yaml", "YAML syntax error");
}

}  // namespace
}  // namespace graspmap::test
