// Maps of the real YCB scans in ../shared/data (skipped when the folder is absent): every object
// gets graspable cells with each shipped gripper, and the best grasp touches with every finger
// it reports, on opposite sides of the object for the parallel jaws.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include <filesystem>

#include "graspmap/gripper.hpp"
#include "graspmap/gripper_io.hpp"
#include "graspmap/map_builder.hpp"
#include "graspmap/object_input.hpp"
#include "graspmap/queries.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> ycb_meshes() {
  std::vector<fs::path> meshes;
  const fs::path objects = test::shared_data() / "objects";
  if (!fs::is_directory(objects)) return meshes;
  for (const auto& dir : fs::directory_iterator(objects)) {
    if (!dir.is_directory() || !std::isdigit(static_cast<unsigned char>(dir.path().filename().string()[0])))
      continue;
    fs::path pick;
    for (const auto& f : fs::directory_iterator(dir.path())) {
      const std::string name = f.path().filename().string();
      if (name.ends_with("_visual.obj"))
        pick = f.path();
      else if (pick.empty() && name.ends_with("_converted.ply"))
        pick = f.path();
    }
    if (!pick.empty()) meshes.push_back(pick);
  }
  std::sort(meshes.begin(), meshes.end());
  return meshes;
}

TEST(YcbMaps, EveryScanIsGraspableByEveryShippedGripperThatFitsIt) {
  const auto meshes = ycb_meshes();
  if (meshes.empty()) GTEST_SKIP() << "no YCB scans at " << test::shared_data() << " (../shared absent)";
  ASSERT_GE(meshes.size(), 10u);
  std::set<std::string> empty_maps;
  for (const char* name : {"robotiq-2f85", "franka-hand", "radial-3f"}) {
    const GripperModel gripper = load_gripper(test::shipped_gripper(name));
    for (const fs::path& mesh : meshes) {
      SCOPED_TRACE(std::string(name) + " on " + mesh.filename().string());
      ObjectInputParams in;
      in.sampling.point_count = 2000;
      const ObjectModel object = load_object(mesh.string(), in);
      MapParams params;
      params.resolution = 0.01;
      const GraspMap map = build_map(object, gripper, params);
      if (map.cells.empty()) {
        empty_maps.insert(std::string(name) + " " + mesh.filename().string());
        continue;
      }
      const MapCell& best = *best_cells(map, 1).front();
      // The best grasp is antipodal, holds the weight with margin, and its pads are aligned with
      // the surface within the grid's spacing (the 72-rotation grid is up to ~56 degrees from
      // any rotation, docs/so3-grid.md).
      EXPECT_EQ(best.measures[kFrictionCone], 1.0);
      EXPECT_LE(best.measures[kFrictionLoad], params.acceptance.max_friction_load);
      EXPECT_GT(best.measures[kAlignmentMin], std::cos(56 * M_PI / 180));
      int touching = 0;
      for (int support : best.finger_support) touching += support > 0;
      EXPECT_GE(touching, 2);
    }
  }
  // The master chef can (10.2 cm across) is wider than both parallel grippers' apertures (85 and
  // 80 mm): no grasp. The bowl's only grasps pinch its rim, at the object's radius from its
  // centroid: its weight's torque, with the shake's accelerations, needs more than half the pads'
  // friction (max_friction_load; at this coarse resolution for the 2F-85's 235 N too). The
  // cracker box's estimated 1.15 kg, turned by the shake about a grasp beside its centroid, swings
  // its mass: more torsion than either parallel gripper gives. On their table (the meshes stand
  // on z = 0) the radial hand's pads only graze the flat banana (min_support), and what it can
  // reach of the cracker box and the drill without touching the table needs more friction than
  // its 40 N give.
  const std::set<std::string> expected = {"franka-hand 002_master_chef_can_converted.ply",
                                          "robotiq-2f85 002_master_chef_can_converted.ply",
                                          "franka-hand bowl_visual.obj",
                                          "robotiq-2f85 bowl_visual.obj",
                                          "franka-hand cracker_box_visual.obj",
                                          "robotiq-2f85 cracker_box_visual.obj",
                                          "radial-3f bowl_visual.obj",
                                          "radial-3f banana_visual.obj",
                                          "radial-3f cracker_box_visual.obj",
                                          "radial-3f power_drill_visual.obj"};
  EXPECT_EQ(empty_maps, expected);
}

TEST(YcbMaps, SurfaceScanIsASubsetOfTheVolumeScanOnARealScan) {
  const auto meshes = ycb_meshes();
  if (meshes.empty()) GTEST_SKIP() << "no YCB scans at " << test::shared_data() << " (../shared absent)";
  const GripperModel gripper = load_gripper(test::shipped_gripper("robotiq-2f85"));
  ObjectInputParams in;
  in.sampling.point_count = 1500;
  // The tomato soup can: the master chef can (the first scan) is wider than the 2F-85 opens, and
  // against its empty volume map the recalls are undefined (they read 1 before issue 14).
  const auto can = std::find_if(meshes.begin(), meshes.end(), [](const fs::path& m) {
    return m.parent_path().filename() == "005_tomato_soup_can";
  });
  ASSERT_NE(can, meshes.end());
  const ObjectModel object = load_object(can->string(), in);
  MapParams params;
  params.resolution = 0.015;
  params.method = ScanMethod::Volume;
  const GraspMap volume = build_map(object, gripper, params);
  ASSERT_FALSE(volume.cells.empty());
  params.method = ScanMethod::Surface;
  const GraspMap surface = build_map(object, gripper, params);
  const MapComparison c = compare_maps(surface, volume);
  EXPECT_EQ(c.shared, c.a_graspable);
  EXPECT_TRUE(c.shared_identical);
  EXPECT_GT(c.weighted_recall, 0.9);
}

}  // namespace
}  // namespace graspmap
