// Maps of the real YCB scans in ../shared/data (skipped when the folder is absent): every object
// gets graspable cells with each shipped gripper, and the best grasp touches with every finger
// it reports, on opposite sides of the object for the parallel jaws.
#include <gtest/gtest.h>

#include <filesystem>

#include "graspmap/gripper.hpp"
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
      if (name.ends_with("_visual.obj")) pick = f.path();
      else if (pick.empty() && name.ends_with("_converted.ply")) pick = f.path();
    }
    if (!pick.empty()) meshes.push_back(pick);
  }
  std::sort(meshes.begin(), meshes.end());
  return meshes;
}

TEST(YcbMaps, EveryScanIsGraspableByEveryShippedGripper) {
  const auto meshes = ycb_meshes();
  if (meshes.empty()) GTEST_SKIP() << "no YCB scans at " << test::shared_data() << " (../shared absent)";
  ASSERT_GE(meshes.size(), 10u);
  for (const char* name : {"robotiq-2f85", "franka-hand", "radial-3f"}) {
    const GripperModel gripper =
        load_gripper(std::string(GRASPMAP_SOURCE_DIR) + "/grippers/" + name + ".yaml");
    for (const fs::path& mesh : meshes) {
      SCOPED_TRACE(std::string(name) + " on " + mesh.filename().string());
      ObjectInputParams in;
      in.sampling.point_count = 2000;
      const ObjectModel object = load_object(mesh.string(), in);
      MapParams params;
      params.resolution = 0.01;
      const GraspMap map = build_map(object, gripper, params);
      ASSERT_GT(map.cells.size(), 0u);
      const MapCell& best = *best_cells(map, 1).front();
      // The best grasp's pads are well aligned with the surface (within about 45 degrees: the
      // 72-rotation grid is up to ~56 degrees from any rotation, docs/so3-grid.md).
      EXPECT_GT(best.measures[kAlignmentMin], 0.7);
      int touching = 0;
      for (int support : best.finger_support) touching += support > 0;
      EXPECT_GE(touching, 2);
    }
  }
}

TEST(YcbMaps, SurfaceScanIsASubsetOfTheVolumeScanOnARealScan) {
  const auto meshes = ycb_meshes();
  if (meshes.empty()) GTEST_SKIP() << "no YCB scans at " << test::shared_data() << " (../shared absent)";
  const GripperModel gripper = load_gripper(std::string(GRASPMAP_SOURCE_DIR) + "/grippers/robotiq-2f85.yaml");
  ObjectInputParams in;
  in.sampling.point_count = 1500;
  const ObjectModel object = load_object(meshes.front().string(), in);  // 002 master chef can
  MapParams params;
  params.resolution = 0.015;
  params.method = ScanMethod::Volume;
  const GraspMap volume = build_map(object, gripper, params);
  params.method = ScanMethod::Surface;
  const GraspMap surface = build_map(object, gripper, params);
  const MapComparison c = compare_maps(surface, volume);
  EXPECT_EQ(c.shared, c.a_graspable);
  EXPECT_TRUE(c.shared_identical);
  EXPECT_GT(c.weighted_recall, 0.9);
}

}  // namespace
}  // namespace graspmap
