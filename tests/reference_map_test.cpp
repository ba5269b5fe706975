// Maps in the object frame and on the grid of another map (ObjectParams::input_from_object,
// MapParams::grid, `graspmap compute --reference`): a cloud mapped on its own map's frame and
// grid reproduces that map bit for bit, and a partial view's map compares with the full one.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analytic_shapes.hpp"
#include "cli_runner.hpp"
#include "graspmap/map.hpp"
#include "graspmap/map_builder.hpp"
#include "graspmap/map_io.hpp"
#include "graspmap/queries.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

using test::CliRun;
using test::lines;
using test::run_cli;
using test::slurp;
using test::write_xyz;

using test::TempDir;

// A 30 x 40 x 50 mm box turned about an oblique axis and moved off the origin, so that the
// principal-axes frame is a real rotation and the centroid is not at the input origin.
Cloud moved_box() {
  Cloud cloud = test::box_cloud({0.03, 0.04, 0.05}, 0.0025);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(0.3, -0.1, 0.05);
  for (auto& p : cloud.points) p = R * p + t;
  for (auto& n : cloud.normals) n = R * n;
  return cloud;
}

MapParams coarse_params() {
  MapParams p;
  p.resolution = 0.01;
  p.threads = 2;
  return p;
}

TEST(ReferenceMap, OwnFrameAndGridReproduceTheMapBitForBit) {
  TempDir dir;
  const GripperModel gripper = test::parallel_gripper();
  Cloud cloud = moved_box();
  cloud.viewpoint = Eigen::Vector3d(0.8, 0.1, 0.3);  // the flags must be reproduced too
  ObjectParams pca;
  pca.frame = FrameMode::PCA;
  const ObjectModel object(cloud, pca);
  ASSERT_FALSE(object.input_from_object().linear().isIdentity(1e-3));
  const GraspMap original = build_map(object, gripper, coarse_params());
  ASSERT_GT(original.cells.size(), 100u);
  write_map(original, dir.file("ref.h5"));
  const GraspMap reference = read_map(dir.file("ref.h5"));

  ObjectParams given;  // frame from the reference; the (ignored) frame mode differs on purpose
  given.input_from_object = reference.input_from_object;
  const ObjectModel again(cloud, given);
  EXPECT_EQ(again.input_from_object().matrix(), object.input_from_object().matrix());
  MapParams params = coarse_params();
  params.grid = reference.grid;
  params.resolution = 0.02;  // ignored: the grid is given
  params.orientations = 576;
  const GraspMap copy = build_map(again, gripper, params);

  const MapComparison c = compare_maps(copy, original);
  EXPECT_TRUE(c.shared_identical);
  EXPECT_EQ(c.shared, std::int64_t(original.cells.size()));
  EXPECT_EQ(c.a_graspable, c.b_graspable);
  EXPECT_EQ(copy.counts.cells_evaluated, original.counts.cells_evaluated);
  EXPECT_EQ(copy.counts.cells_collision_free, original.counts.cells_collision_free);
  EXPECT_EQ(copy.counts.cells_in_grid, original.counts.cells_in_grid);
  EXPECT_EQ(copy.input_from_object, original.input_from_object);
  ASSERT_EQ(copy.cells.size(), original.cells.size());
  for (std::size_t i = 0; i < copy.cells.size(); ++i)
    ASSERT_EQ(copy.cells[i].unobserved, original.cells[i].unobserved) << "cell " << copy.cells[i].cell_id;
  EXPECT_EQ(copy.parameters.at("resolution"), original.grid.resolution);
  EXPECT_EQ(copy.parameters.at("orientations"), MapParams{}.orientations);
}

TEST(ReferenceMap, PartialViewInTheFullMapsFrameCompares) {
  const GripperModel gripper = test::parallel_gripper();
  const Cloud full_cloud = moved_box();
  const ObjectModel full(full_cloud);
  const GraspMap full_map = build_map(full, gripper, coarse_params());

  Cloud view;  // what a sensor at `eye` sees: the faces turned toward it
  const Eigen::Vector3d eye(0.9, -0.1, 0.05);
  for (std::size_t i = 0; i < full_cloud.points.size(); ++i)
    if (full_cloud.normals[i].dot(eye - full_cloud.points[i]) > 0) {
      view.points.push_back(full_cloud.points[i]);
      view.normals.push_back(full_cloud.normals[i]);
    }
  view.viewpoint = eye;
  ASSERT_LT(view.points.size(), full_cloud.points.size() * 3 / 4);

  // In its own centroid frame the partial map is on another grid...
  const GraspMap own = build_map(ObjectModel(view), gripper, coarse_params());
  EXPECT_GRASPMAP_ERROR(compare_maps(own, full_map), "maps are on different grids");

  // ... in the full map's frame and grid it compares.
  ObjectParams given;
  given.input_from_object = full_map.input_from_object;
  const ObjectModel partial(view, given);
  // The points keep their place relative to the full model: the same object-frame coordinates.
  for (std::size_t i = 0; i < 10; ++i) {
    const Eigen::Vector3d in_full = full.input_from_object().inverse() * view.points[i];
    EXPECT_LT((partial.points()[i] - in_full).norm(), 1e-12);
  }
  MapParams params = coarse_params();
  params.grid = full_map.grid;
  const GraspMap partial_map = build_map(partial, gripper, params);
  EXPECT_EQ(partial_map.observation, Observation::SingleView);
  EXPECT_EQ(partial_map.input_from_object, full_map.input_from_object);
  const MapComparison c = compare_maps(partial_map, full_map);
  EXPECT_GT(c.shared, 0);
  EXPECT_GT(c.a_graspable, 0);
  EXPECT_LT(c.recall, 1.0);
}

TEST(ReferenceMap, BadFramesAndGridsAreRefused) {
  const Cloud cloud = moved_box();
  ObjectParams skew;
  skew.input_from_object = Eigen::Matrix4d::Identity();
  (*skew.input_from_object)(0, 1) = 0.5;
  EXPECT_GRASPMAP_ERROR(ObjectModel(cloud, skew), "box", "not a rigid transform");
  ObjectParams mirror;
  mirror.input_from_object = Eigen::Matrix4d::Identity();
  (*mirror.input_from_object)(2, 2) = -1;
  EXPECT_GRASPMAP_ERROR(ObjectModel(cloud, mirror), "not a rigid transform");

  const ObjectModel object(cloud);
  const GripperModel gripper = test::parallel_gripper();
  MapParams params = coarse_params();
  params.grid = map_grid(object, gripper, params);
  params.grid->dims.y() = 0;
  EXPECT_GRASPMAP_ERROR(build_map(object, gripper, params), "grid: dims must be >= 1");
  params.grid = map_grid(object, gripper, coarse_params());
  params.grid->orientation_count = 100;
  EXPECT_GRASPMAP_ERROR(build_map(object, gripper, params), "orientation_count");
  params.grid = map_grid(object, gripper, coarse_params());
  params.grid->resolution = -1;
  EXPECT_GRASPMAP_ERROR(build_map(object, gripper, params), "grid: resolution");
}

// ------------------------------------------------------------------------------------------
// The CLI: compute --reference
// ------------------------------------------------------------------------------------------

TEST(ReferenceMapCli, ComputeOnAReferenceMap) {
  TempDir dir;
  const Cloud full_cloud = moved_box();
  const std::string full = write_xyz(dir, "full.xyz", full_cloud);
  const std::string gripper = test::shipped_gripper("robotiq-2f85");
  // No support: a moved box resting on a corner would leave few cells (the support is tested in
  // SupportCli; here the frame and the grid are).
  const std::string common = " --gripper " + gripper + " -q --support none";
  CliRun r =
      run_cli("compute " + full + common + " --frame pca --resolution 0.01 -o " + dir.file("ref.h5"), dir);
  ASSERT_EQ(r.code, 0) << r.err;

  // The same cloud on its own map: the same map.
  r = run_cli(
      "compute " + full + common + " --reference " + dir.file("ref.h5") + " -o " + dir.file("again.h5"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("object frame and grid from"), std::string::npos) << r.out;
  r = run_cli("compare " + dir.file("again.h5") + " " + dir.file("ref.h5") + " --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto same = nlohmann::json::parse(r.out);
  EXPECT_TRUE(same["shared_identical"].get<bool>());
  EXPECT_GT(same["b_graspable"].get<long>(), 0);
  EXPECT_EQ(same["shared"], same["b_graspable"]);
  EXPECT_EQ(same["a_graspable"], same["b_graspable"]);

  // A partial view (its points, with the sensor position) against the full map's grid.
  Cloud view;
  const Eigen::Vector3d eye(0.9, -0.1, 0.05);
  for (std::size_t i = 0; i < full_cloud.points.size(); ++i)
    if (full_cloud.normals[i].dot(eye - full_cloud.points[i]) > 0) {
      view.points.push_back(full_cloud.points[i]);
      view.normals.push_back(full_cloud.normals[i]);
    }
  const std::string partial = write_xyz(dir, "view.xyz", view);
  r = run_cli("compute " + partial + common + " --normal-cone 75 --viewpoint 0.9,-0.1,0.05 --reference " +
                  dir.file("ref.h5") + " --json -o " + dir.file("view.h5"),
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["observation"], "single_view");
  r = run_cli("compare " + dir.file("view.h5") + " " + dir.file("ref.h5") + " --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto cmp = nlohmann::json::parse(r.out);
  EXPECT_GT(cmp["shared"].get<long>(), 0) << r.out;
  EXPECT_LT(cmp["recall"].get<double>(), 1.0);

  // The grid and the frame come from the reference: the options that would set them are refused.
  for (const char* option : {" --resolution 0.01", " --orientations 576", " --frame pca"}) {
    r = run_cli("compute " + full + common + " --reference " + dir.file("ref.h5") + option + " -o " +
                    dir.file("x.h5"),
                dir);
    EXPECT_EQ(r.code, 2) << option << ": " << r.err;
    EXPECT_NE(r.err.find("--reference"), std::string::npos) << r.err;
  }
  // A reference that is not a map.
  r = run_cli("compute " + full + common + " --reference " + full + " -o " + dir.file("x.h5"), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("full.xyz"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.h5")));
}

// ------------------------------------------------------------------------------------------
// The CLI: --support, --up, and the support in info and in --reference maps
// ------------------------------------------------------------------------------------------

TEST(SupportCli, ComputeRestsTheObjectOnItsSupportAndInfoShowsIt) {
  TempDir dir;
  // A 40 x 60 x 80 mm box standing on z = 0 (x = y = 0 at its centre, as YCB meshes are).
  const std::string box =
      write_xyz(dir, "box.xyz", test::box_cloud({0.04, 0.06, 0.08}, 0.003, Eigen::Vector3d(0, 0, 0.04)));
  const std::string gripper =
      " --gripper " + std::string(GRASPMAP_SOURCE_DIR) + "/grippers/robotiq-2f85.yaml -q";
  const std::string common = gripper + " --resolution 0.01 --orientations 72";
  CliRun r = run_cli("compute " + box + common + " -o " + dir.file("table.h5"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("support: plane n = [+0.0000 +0.0000 +1.0000], offset +0.0400 m"), std::string::npos)
      << r.out;
  r = run_cli("info " + dir.file("table.h5") + " --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto info = nlohmann::json::parse(r.out);
  EXPECT_EQ(info["support"]["normal"], nlohmann::json({0.0, 0.0, 1.0}));
  EXPECT_NEAR(info["support"]["offset"].get<double>(), 0.04, 1e-12);  // the centroid is 4 cm up
  r = run_cli("info " + dir.file("table.h5"), dir);
  EXPECT_NE(r.out.find("support: plane"), std::string::npos) << r.out;

  r = run_cli("compute " + box + common + " --support none -o " + dir.file("free.h5"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("support: none"), std::string::npos) << r.out;
  r = run_cli("info " + dir.file("free.h5") + " --json", dir);
  EXPECT_TRUE(nlohmann::json::parse(r.out)["support"].is_null()) << r.out;
  r = run_cli("compare " + dir.file("table.h5") + " " + dir.file("free.h5") + " --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto cmp = nlohmann::json::parse(r.out);
  EXPECT_LT(cmp["a_graspable"].get<long>(), cmp["b_graspable"].get<long>());  // the table takes cells
  EXPECT_EQ(cmp["shared"], cmp["a_graspable"]);                               // ... and adds none

  // Lying on its side (+x up): another plane, the same map as the box turned over would give.
  r = run_cli("compute " + box + common + " --up 1,0,0 -o " + dir.file("side.h5"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("support: plane n = [+0.0000 +0.0000 +1.0000], offset +0.0200 m"), std::string::npos)
      << r.out;

  // A map on another's grid and frame takes its support too: the same cells.
  r = run_cli(
      "compute " + box + gripper + " --reference " + dir.file("table.h5") + " -o " + dir.file("ref.h5"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run_cli("compare " + dir.file("ref.h5") + " " + dir.file("table.h5") + " --json", dir);
  EXPECT_TRUE(nlohmann::json::parse(r.out)["shared_identical"].get<bool>()) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["a_graspable"], nlohmann::json::parse(r.out)["b_graspable"]);

  // Bad values: one line naming the option, exit 1, nothing written.
  for (const auto& [option, message] : std::vector<std::pair<std::string, std::string>>{
           {"--support plane=0,0,1", "--support: expected auto, none, z=H or plane=a,b,c,d"},
           {"--support z=abc", "--support: expected"},
           {"--support sideways", "--support: expected"},
           {"--support plane=0,0,0,1", "--support plane=a,b,c,d: must be a finite non-zero vector"},
           {"--support z=0.07", "centroid lies 0.03 m below the support plane"},
           {"--up 0,0,0", "--up: must be a finite non-zero vector"}}) {
    r = run_cli("compute " + box + common + " " + option + " -o " + dir.file("bad.h5"), dir);
    EXPECT_EQ(r.code, 1) << option;
    EXPECT_NE(r.err.find(message), std::string::npos) << option << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("bad.h5"))) << option;
  }
}

}  // namespace
}  // namespace graspmap
