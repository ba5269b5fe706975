#pragma once
// A small design study on disk for the design tests: two analytic objects written as
// "x y z nx ny nz" files and a design file naming shipped grippers (from the source tree) and a
// coarse grid, so that each map takes a fraction of a second.
#include <gtest/gtest.h>

#include <string>

#include "graspmap/design.hpp"
#include "graspmap/error.hpp"

#include "analytic_shapes.hpp"
#include "cli_runner.hpp"
#include "test_util.hpp"

namespace graspmap::test {

/// The source tree's shipped grippers (load options' gripper_dir; the CLI finds build/share's).
inline std::string source_gripper_dir() { return std::string(GRASPMAP_SOURCE_DIR) + "/grippers"; }

/// The map settings every design test uses: coarse, few orientations.
inline const char* kCoarseMap = "map: {resolution: 0.012, orientations: 72, threads: 2}\n";

/// Writes objects/box.xyz and objects/cylinder.xyz into `dir`.
inline void write_design_objects(const TempDir& dir) {
  std::filesystem::create_directories(dir.path() / "objects");
  write_xyz(dir, "objects/box.xyz", box_cloud(Eigen::Vector3d(0.05, 0.04, 0.07), 0.004));
  write_xyz(dir, "objects/cylinder.xyz", cylinder_cloud(0.025, 0.08, 0.004));
}

/// A study of two designs (the 2F-85 at two apertures) on both objects: 4 maps.
inline std::string write_design_file(const TempDir& dir, const std::string& name = "study.yaml") {
  write_design_objects(dir);
  return dir.write(name, std::string("base: robotiq-2f85\n"
                                     "sweep:\n  max_aperture: [0.07, 0.085]\n"
                                     "objects:\n  - objects/*.xyz\n") +
                             kCoarseMap + "metrics: {grade: 0.3, k: 5}\n");
}

/// Load options that find the source tree's shipped grippers.
inline DesignLoadOptions shipped() {
  DesignLoadOptions o;
  o.gripper_dir = source_gripper_dir();
  return o;
}

/// Parses `text` as <dir>/bad.yaml and returns the error message ("" when it parses).
inline std::string design_error(const TempDir& dir, const std::string& text) {
  write_design_objects(dir);
  const std::string path = dir.write("bad.yaml", text);
  try {
    load_design(path, shipped());
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

/// The message is one line that starts with the file and names the field.
inline void expect_field_error(const std::string& message, const std::string& field,
                               const std::string& problem) {
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_NE(message.find("bad.yaml: "), std::string::npos) << message;
  EXPECT_NE(message.find(field), std::string::npos) << "expected " << field << " in: " << message;
  EXPECT_NE(message.find(problem), std::string::npos) << "expected " << problem << " in: " << message;
}

}  // namespace graspmap::test
