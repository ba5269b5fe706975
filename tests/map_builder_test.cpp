// Map generators: the surface scan's cells are a subset of the volume scan's with identical
// values, results do not depend on the thread count, and the surface scan finds the good cells.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "analytic_shapes.hpp"
#include "graspmap/gripper_io.hpp"
#include "graspmap/map_builder.hpp"
#include "graspmap/object_input.hpp"
#include "graspmap/queries.hpp"
#include "map/surface_scan.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

bool same_bits(const MapCell& a, const MapCell& b) {
  return a.cell_id == b.cell_id &&
         std::memcmp(a.measures.data(), b.measures.data(), sizeof(double) * kMeasureCount) == 0 &&
         a.position == b.position && a.rotation.coeffs() == b.rotation.coeffs() &&
         a.finger_support == b.finger_support && a.finger_travel == b.finger_travel;
}

class MapBuilderBox : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    object_ = new ObjectModel(test::box_cloud({0.03, 0.04, 0.05}, 0.0025));
    gripper_ = new GripperModel(test::parallel_gripper());
  }
  static void TearDownTestSuite() {
    delete object_;
    delete gripper_;
  }
  static MapParams params(ScanMethod method, int threads) {
    return test::coarse_box_map_params(method, threads);
  }
  static ObjectModel* object_;
  static GripperModel* gripper_;
};
ObjectModel* MapBuilderBox::object_ = nullptr;
GripperModel* MapBuilderBox::gripper_ = nullptr;

TEST_F(MapBuilderBox, SurfaceCellsAreASubsetOfVolumeCellsWithIdenticalValues) {
  const GraspMap volume = build_map(*object_, *gripper_, params(ScanMethod::Volume, 2));
  const GraspMap surface = build_map(*object_, *gripper_, params(ScanMethod::Surface, 2));
  ASSERT_GT(surface.cells.size(), 50u);
  EXPECT_EQ(volume.counts.cells_evaluated, volume.grid.cell_count());
  EXPECT_LT(surface.counts.cells_evaluated, volume.counts.cells_evaluated / 2);
  std::unordered_map<std::int64_t, const MapCell*> by_id;
  for (const MapCell& c : volume.cells) by_id[c.cell_id] = &c;
  for (const MapCell& c : surface.cells) {
    auto it = by_id.find(c.cell_id);
    ASSERT_NE(it, by_id.end()) << "surface cell " << c.cell_id << " missing from the volume map";
    EXPECT_TRUE(same_bits(c, *it->second)) << "cell " << c.cell_id << " differs";
  }
  // The surface scan finds the cells that matter: grade-weighted recall of the volume map.
  double total = 0, found = 0;
  std::unordered_map<std::int64_t, bool> in_surface;
  for (const MapCell& c : surface.cells) in_surface[c.cell_id] = true;
  for (const MapCell& c : volume.cells) {
    total += c.measures[kGrade];
    if (in_surface.count(c.cell_id)) found += c.measures[kGrade];
  }
  ASSERT_GT(total, 0);
  EXPECT_GT(found / total, 0.9);
}

TEST_F(MapBuilderBox, SameBitsForOneAndTwoThreads) {
  for (ScanMethod method : {ScanMethod::Surface, ScanMethod::Volume}) {
    const GraspMap one = build_map(*object_, *gripper_, params(method, 1));
    const GraspMap two = build_map(*object_, *gripper_, params(method, 2));
    ASSERT_EQ(one.cells.size(), two.cells.size());
    for (std::size_t i = 0; i < one.cells.size(); ++i)
      ASSERT_TRUE(same_bits(one.cells[i], two.cells[i])) << "cell index " << i;
    EXPECT_EQ(one.counts.cells_evaluated, two.counts.cells_evaluated);
    EXPECT_EQ(one.counts.cells_collision_free, two.counts.cells_collision_free);
  }
}

TEST_F(MapBuilderBox, EpsilonMatchesTheWholeHullOnEveryKeptCell) {
  // The map's epsilon_l1 (the nearest-facet search) against the whole Qhull hull that
  // `graspmap quality` and MeasureParams::volume use, on the same cells' patches.
  const MapParams p = params(ScanMethod::Surface, 2);
  const GraspMap map = build_map(*object_, *gripper_, p);
  const CellEvaluator evaluator(*object_, *gripper_, map.grid, p);
  MeasureParams whole = evaluator.measure_params();
  whole.volume = true;
  EvaluationWorkspace ws;
  MapCell cell;
  int closures = 0;
  for (const MapCell& kept : map.cells) {
    ASSERT_EQ(evaluator.evaluate_cell(kept.cell_id, ws, cell), PoseOutcome::Graspable);
    MeasureValues v = cell.measures;
    add_wrench_measures(ws.patches, evaluator.object_context(), whole, ws.wrench, v);
    EXPECT_EQ(v[kForceClosure], kept.measures[kForceClosure]) << kept.cell_id;
    EXPECT_NEAR(v[kEpsilonL1], kept.measures[kEpsilonL1], 1e-9) << kept.cell_id;
    EXPECT_GT(v[kGwsVolumeL1], 0);
    closures += kept.measures[kForceClosure] > 0;
  }
  EXPECT_GT(closures, 0);
}

TEST_F(MapBuilderBox, CellsAreSortedAndAtTheirCanonicalPoses) {
  const GraspMap map = build_map(*object_, *gripper_, params(ScanMethod::Surface, 2));
  ASSERT_FALSE(map.cells.empty());
  EXPECT_TRUE(std::is_sorted(map.cells.begin(), map.cells.end(),
                             [](const MapCell& a, const MapCell& b) { return a.cell_id < b.cell_id; }));
  for (const MapCell& c : map.cells) {
    const std::int64_t voxel = c.cell_id / map.grid.orientation_count;
    EXPECT_EQ(c.position, map.grid.voxel_center(voxel));
    EXPECT_GE(c.measures[kGrade], 0.0);
    EXPECT_LE(c.measures[kGrade], 1.0);
    EXPECT_EQ(c.finger_support.size(), 2u);
    // The wrench measures by default, but for the volume (MeasureParams::volume).
    EXPECT_GE(c.measures[kEpsilonL1], 0.0);
    EXPECT_EQ(c.measures[kForceClosure], c.measures[kEpsilonL1] > 0 ? 1.0 : 0.0);
    EXPECT_TRUE(std::isnan(c.measures[kGwsVolumeL1]));
  }
  EXPECT_EQ(map.counts.cells_graspable, std::int64_t(map.cells.size()));
  EXPECT_EQ(map.counts.cells_in_grid, map.grid.cell_count());
}

TEST_F(MapBuilderBox, ProgressCanCancelEitherMethod) {
  // More in tests/progress_test.cpp.
  for (ScanMethod method : {ScanMethod::Surface, ScanMethod::Volume}) {
    std::int64_t calls = 0, total = 0;
    const auto stop_in_evaluation = [&](ProgressStage stage, std::int64_t done, std::int64_t t) {
      if (stage != ProgressStage::Evaluation || done == 0) return true;
      ++calls;
      total = t;
      return false;
    };
    EXPECT_THROW(build_map(*object_, *gripper_, params(method, 1), stop_in_evaluation), Cancelled);
    // One thread: the block that reported is the last one run.
    EXPECT_EQ(calls, 1);
    EXPECT_GT(total, 1);
  }
}

TEST_F(MapBuilderBox, PoseEvaluatorGivesTheMapCellsAtTheirPoses) {
  const MapParams p = params(ScanMethod::Surface, 1);
  const GraspMap map = build_map(*object_, *gripper_, p);
  ASSERT_GT(map.cells.size(), 50u);
  const CellEvaluator evaluator(*object_, *gripper_, map.grid, p);
  EvaluationWorkspace workspace;
  for (std::size_t i = 0; i < map.cells.size(); i += 7) {
    const MapCell& c = map.cells[i];
    MapCell at_pose;
    ASSERT_EQ(evaluator.evaluate_pose(c.position, c.rotation, workspace, at_pose), PoseOutcome::Graspable);
    EXPECT_EQ(at_pose.cell_id, -1);
    at_pose.cell_id = c.cell_id;
    EXPECT_TRUE(same_bits(at_pose, c)) << "cell " << c.cell_id;
  }
}

TEST_F(MapBuilderBox, PoseEvaluatorNamesWhyAPoseFails) {
  const MapParams p = params(ScanMethod::Surface, 1);
  const CellEvaluator evaluator(*object_, *gripper_, map_grid(*object_, *gripper_, p), p);
  EvaluationWorkspace workspace;
  MapCell cell;
  cell.cell_id = 42;
  // The wrist at the box's centre: the palm is inside the object.
  EXPECT_EQ(evaluator.evaluate_pose(Eigen::Isometry3d::Identity(), workspace, cell), PoseOutcome::Collision);
  // Far from the object: nothing to touch.
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(1, 0, 0);
  EXPECT_EQ(evaluator.evaluate_pose(far, workspace, cell), PoseOutcome::TooFewContacts);
  EXPECT_EQ(cell.cell_id, 42);  // left as it was
  // The best cell as a rigid transform: graspable, with (to round-off) the cell's grade.
  const GraspMap map = build_map(*object_, *gripper_, p);
  const MapCell& best = *best_cells(map, 1).front();
  ASSERT_EQ(evaluator.evaluate_pose(object_from_wrist(best), workspace, cell), PoseOutcome::Graspable);
  EXPECT_NEAR(cell.measures[kGrade], best.measures[kGrade], 1e-9);
  EXPECT_TRUE(cell.position.isApprox(best.position));
}

// The surface scan's pruning (docs/map-builder.md, "Surface scan", step 4) is lossless: every
// candidate it drops is one the evaluator rejects, so the map holds exactly the graspable cells of
// all the unpruned candidates, bit for bit.
void expect_pruning_lossless(const ObjectModel& object, const GripperModel& gripper,
                             const MapParams& params) {
  const CellEvaluator evaluator(object, gripper, map_grid(object, gripper, params), params);
  const std::vector<std::int64_t> all =
      detail::surface_scan_cells(evaluator, params.surface, 2, {}, detail::SurfacePruning::None);
  const std::vector<std::int64_t> pruned =
      detail::surface_scan_cells(evaluator, params.surface, 2, {}, detail::SurfacePruning::Lossless);
  EXPECT_TRUE(std::includes(all.begin(), all.end(), pruned.begin(), pruned.end()));
  EXPECT_LT(pruned.size(), all.size() * 3 / 4) << "the pruning should drop a good share";
  EvaluationWorkspace workspace;
  MapCell cell;
  std::vector<MapCell> expected;
  for (std::int64_t id : all)
    if (evaluator.evaluate_cell(id, workspace, cell) == PoseOutcome::Graspable) expected.push_back(cell);
  ASSERT_GT(expected.size(), 10u);
  const GraspMap map = build_map(object, gripper, params);
  EXPECT_EQ(map.counts.cells_evaluated, std::int64_t(pruned.size()));
  ASSERT_EQ(map.cells.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i)
    ASSERT_TRUE(same_bits(map.cells[i], expected[i])) << "cell index " << i << ", id " << expected[i].cell_id;
}

TEST_F(MapBuilderBox, SurfacePruningDropsOnlyCellsTheEvaluatorRejects) {
  expect_pruning_lossless(*object_, *gripper_, params(ScanMethod::Surface, 2));
}

TEST(SurfacePruning, DropsOnlyRejectedCellsOfACylinderOnItsSupport) {
  ObjectParams standing;
  standing.support = SupportPlane{Eigen::Vector3d::UnitZ(), 0.04};  // the bottom cap, z = -0.04
  const ObjectModel cylinder(test::cylinder_cloud(0.03, 0.08, 0.003), standing);
  ASSERT_TRUE(cylinder.support().has_value());
  MapParams params = test::coarse_box_map_params(ScanMethod::Surface, 2);
  params.resolution = 0.01;
  expect_pruning_lossless(cylinder, test::parallel_gripper(), params);
}

TEST(SurfacePruning, DropsOnlyRejectedCellsOfTheSoupCan) {
  const ObjectModel can = load_object(std::string(GRASPMAP_SOURCE_DIR) + "/examples/005_tomato_soup_can.obj",
                                      ObjectInputParams{});
  ASSERT_TRUE(can.support().has_value());  // it stands on its lowest point's plane
  MapParams params;
  params.resolution = 0.01;
  expect_pruning_lossless(can, load_gripper(test::shipped_gripper("robotiq-2f85")), params);
}

}  // namespace
}  // namespace graspmap
