// The pose-level evaluator (a map's values at its cells, bit for bit; poses between cells; the
// reasons a pose fails) and the pose regions (connectivity, bounds, the sampler, determinism), on
// a box standing on a table with a clutter box beside it, and on hand-made maps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "analytic_shapes.hpp"
#include "graspmap/map_query.hpp"
#include "graspmap/planner.hpp"
#include "graspmap/pose_evaluator.hpp"
#include "graspmap/pose_regions.hpp"
#include "graspmap/queries.hpp"
#include "graspmap/so3_grid.hpp"
#include "plan_scenes.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

using test::kClutterCenter;
using test::kClutterSize;
using test::kObjectCenter;
using test::kObjectSize;

MapParams table_map_params(int threads = 1) {
  MapParams p;
  p.resolution = 0.01;
  p.orientations = 88;
  p.threads = threads;
  return p;
}

// The box of tests/plan_scenes.hpp on the table z = 0 (world frame), the clutter box beside it as
// obstacle points, and its map: built once.
class TableBox : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ObjectParams params;
    params.support = SupportPlane{Eigen::Vector3d::UnitZ(), 0.0};
    params.obstacles = test::standing_box(kClutterSize, kClutterCenter, 0.004).points;
    object_ = new std::shared_ptr<const ObjectModel>(
        std::make_shared<const ObjectModel>(test::standing_box(kObjectSize, kObjectCenter, 0.004), params));
    gripper_ = new GripperModel(test::parallel_gripper());
    map_ = new GraspMap(build_map(**object_, *gripper_, table_map_params()));
  }
  static void TearDownTestSuite() {
    delete map_;
    delete gripper_;
    delete object_;
  }
  static Eigen::Isometry3d world_from_object() { return Eigen::Isometry3d(map_->input_from_object); }
  static PoseEvaluator evaluator(PoseConstraints constraints = {}) {
    return PoseEvaluator(*object_, *gripper_, table_map_params(), map_->grid, world_from_object(),
                         constraints);
  }
  // A top-down wrist (world frame), finger 1 closing along world +x, wrist origin at `p`.
  static Eigen::Isometry3d top_down_world(const Eigen::Vector3d& p) { return test::top_down_pose(p); }

  static std::shared_ptr<const ObjectModel>* object_;
  static GripperModel* gripper_;
  static GraspMap* map_;
};
std::shared_ptr<const ObjectModel>* TableBox::object_ = nullptr;
GripperModel* TableBox::gripper_ = nullptr;
GraspMap* TableBox::map_ = nullptr;

using test::same_bits;

TEST_F(TableBox, PoseEvaluatorGivesEveryKeptCellItsValuesBitForBit) {
  ASSERT_GT(map_->cells.size(), 100u);
  ASSERT_GT(map_->outcomes.collision_support, 0);  // the table and the clutter are in the scene
  ASSERT_GT(map_->outcomes.collision_obstacle, 0);
  const PoseEvaluator e = evaluator();
  EvaluationWorkspace ws;
  for (const MapCell& c : map_->cells) {
    const PoseGrade g = e.grade(c.position, c.rotation, ws);
    ASSERT_TRUE(g.accepted()) << c.cell_id << ": " << pose_reason(g);
    EXPECT_EQ(pose_reason(g), "accepted");
    EXPECT_TRUE(same_bits(g.cell.measures, c.measures)) << c.cell_id;
    EXPECT_EQ(g.cell.finger_support, c.finger_support) << c.cell_id;
    EXPECT_EQ(g.cell.finger_travel, c.finger_travel) << c.cell_id;
    EXPECT_EQ(g.cell.unobserved, c.unobserved);
    EXPECT_EQ(g.cell.cell_id, -1);
  }
  // In the world frame (through world_from_object, so to round-off): the same outcome and grade.
  for (std::size_t i = 0; i < map_->cells.size(); i += 5) {
    const MapCell& c = map_->cells[i];
    const PoseGrade g = e.grade_world(world_from_object() * object_from_wrist(c), ws);
    ASSERT_TRUE(g.accepted()) << c.cell_id << ": " << pose_reason(g);
    EXPECT_NEAR(g.grade(), c.measures[kGrade], 1e-9) << c.cell_id;
  }
}

TEST_F(TableBox, APoseBetweenCellsIsGradedAndFailuresNameTheirReason) {
  const PoseEvaluator e = evaluator();
  EvaluationWorkspace ws;
  // Top-down on the box's top, centred, the pads 2.5 cm below its top face: graspable, and so is
  // the same grasp 3 mm lower (between two grid heights of the 1 cm grid).
  const double top = kObjectSize.z();
  for (double dz : {0.0, -0.003, -0.0055}) {
    const PoseGrade g = e.grade_world(top_down_world({0, 0, top + 0.015 + dz}), ws);
    EXPECT_TRUE(g.accepted()) << dz << ": " << pose_reason(g);
    EXPECT_NEAR(g.opening_width, kObjectSize.x(), 0.005);
    EXPECT_GT(g.grade(), 0.0);
  }
  // Pushed down until the fingers go through the table.
  const PoseGrade through = e.grade_world(top_down_world({0, 0, 0.03}), ws);
  EXPECT_EQ(through.outcome, PoseOutcome::Collision);
  EXPECT_EQ(pose_reason(through), "collision_table");
  EXPECT_TRUE(std::isnan(through.grade()));
  // The palm down on the clutter box (its top at 8 cm, x from 5.5 to 9.5 cm), the fingers clear
  // of the object and the table.
  const PoseGrade clutter = e.grade_world(top_down_world({0.09, 0, 0.07}), ws);
  EXPECT_EQ(clutter.outcome, PoseOutcome::Collision);
  EXPECT_EQ(pose_reason(clutter), "collision_other_clusters");
  // Far above: nothing to touch.
  EXPECT_EQ(pose_reason(e.grade_world(top_down_world({0, 0, 0.5}), ws)), "too_few_contacts");
  // The world-frame constraints: a cone about the horizontal x axis rejects the top-down grasp, a
  // 3 cm width limit rejects its 5 cm opening.
  PoseConstraints side;
  side.approach_direction = Eigen::Vector3d(1, 0, 0);
  side.approach_cone = 0.5;
  const PoseGrade coned = evaluator(side).grade_world(top_down_world({0, 0, top + 0.015}), ws);
  EXPECT_EQ(coned.outcome, PoseOutcome::Graspable);
  EXPECT_EQ(pose_reason(coned), "approach_cone");
  PoseConstraints down;
  down.approach_direction = Eigen::Vector3d(0, 0, -1);
  down.approach_cone = 0.5;
  EXPECT_TRUE(evaluator(down).grade_world(top_down_world({0, 0, top + 0.015}), ws).accepted());
  down.max_width = 0.03;
  EXPECT_EQ(pose_reason(evaluator(down).grade_world(top_down_world({0, 0, top + 0.015}), ws)), "max_width");
  EXPECT_EQ(e.open_gripper_collision_world(top_down_world({0, 0, 0.03})), CollisionCause::Support);
  EXPECT_EQ(e.open_gripper_collision_world(top_down_world({0, 0, 0.5})), CollisionCause::None);
}

// A map on a 3 x 3 x 1 grid of the 72-rotation grid with the given (voxel x, voxel y, orientation, grade)
// cells.
GraspMap handmade_map(const std::vector<std::tuple<int, int, int, double>>& cells) {
  GraspMap map;
  map.grid.origin = Eigen::Vector3d(0, 0, 0);
  map.grid.resolution = 0.01;
  map.grid.dims = Eigen::Vector3i(3, 3, 1);
  map.grid.orientation_count = 72;
  const std::vector<Eigen::Quaterniond> q = orientation_grid(72);
  for (const auto& [x, y, o, grade] : cells) {
    MapCell c;
    const std::int64_t voxel = map.grid.voxel_index({x, y, 0});
    c.cell_id = map.grid.cell_id(voxel, o);
    c.position = map.grid.voxel_center(voxel);
    c.rotation = q[std::size_t(o)];
    c.measures[kGrade] = grade;
    map.cells.push_back(c);
  }
  std::sort(map.cells.begin(), map.cells.end(),
            [](const MapCell& a, const MapCell& b) { return a.cell_id < b.cell_id; });
  return map;
}

std::vector<const MapCell*> all_cells(const GraspMap& map) {
  std::vector<const MapCell*> out;
  for (const MapCell& c : map.cells) out.push_back(&c);
  return out;
}

TEST(PoseRegions, OrientationNeighboursAreSymmetricAndFew) {
  EXPECT_NEAR(orientation_spacing(88), M_PI / 3, 1e-15);
  EXPECT_NEAR(orientation_spacing(576), M_PI / 6, 1e-15);
  EXPECT_GRASPMAP_ERROR(orientation_spacing(100), "orientation count");
  for (int n : {72, 88, 600}) {
    const std::vector<std::vector<int>> nb = orientation_neighbours(n);
    ASSERT_EQ(nb.size(), std::size_t(n));
    const std::vector<Eigen::Quaterniond> q = orientation_grid(n);
    for (int i = 0; i < n; ++i) {
      EXPECT_GE(nb[std::size_t(i)].size(), 8u) << n << " " << i;
      EXPECT_LE(nb[std::size_t(i)].size(), 18u) << n << " " << i;
      for (int j : nb[std::size_t(i)]) {
        EXPECT_NE(i, j);
        const auto& back = nb[std::size_t(j)];
        EXPECT_TRUE(std::find(back.begin(), back.end(), i) != back.end()) << n << ": " << i << " " << j;
        EXPECT_LE(2 * std::acos(std::min(1.0, std::abs(q[std::size_t(i)].dot(q[std::size_t(j)])))),
                  orientation_neighbour_angle(n) + 1e-12);
      }
    }
  }
}

TEST(PoseRegions, CellsJoinThroughPositionAndOrientationNeighbours) {
  const std::vector<std::vector<int>> nb = orientation_neighbours(72);
  const int near = nb[0].front();
  const auto adjacent = [&](int a, int b) {
    return a == b ||
           std::find(nb[std::size_t(a)].begin(), nb[std::size_t(a)].end(), b) != nb[std::size_t(a)].end();
  };
  int far = 1;  // a rotation that is a neighbour of neither
  while (adjacent(0, far) || adjacent(near, far)) ++far;
  // (0,0) and (1,0) with rotation 0, (1,0) also with a neighbouring rotation: one region; (1,1)
  // with rotation 0 joins it diagonally only when 26-connected; (0,0) with a far rotation stands
  // alone.
  const GraspMap map =
      handmade_map({{0, 0, 0, 0.5}, {1, 0, 0, 0.7}, {1, 0, near, 0.6}, {2, 1, 0, 0.9}, {0, 0, far, 0.2}});
  const std::vector<PoseRegion> r26 = pose_regions(map, all_cells(map), 26);
  ASSERT_EQ(r26.size(), 2u);
  EXPECT_EQ(r26[0].cell_ids.size(), 4u);
  EXPECT_EQ(r26[0].id, 0);
  EXPECT_DOUBLE_EQ(r26[0].best_grade, 0.9);
  EXPECT_DOUBLE_EQ(r26[0].mean_grade, (0.5 + 0.7 + 0.6 + 0.9) / 4);
  EXPECT_EQ(r26[0].best_cell_id, map.grid.cell_id(map.grid.voxel_index({2, 1, 0}), 0));
  EXPECT_TRUE(r26[0].position_bounds.min().isApprox(Eigen::Vector3d(-0.005, -0.005, -0.005)));
  EXPECT_TRUE(r26[0].position_bounds.max().isApprox(Eigen::Vector3d(0.025, 0.015, 0.005)));
  EXPECT_GT(r26[0].max_angle, 0.0);
  EXPECT_EQ(r26[1].cell_ids.size(), 1u);
  EXPECT_DOUBLE_EQ(r26[1].max_angle, 0.0);
  EXPECT_NEAR(std::abs(r26[1].central_rotation.dot(orientation_grid(72)[std::size_t(far)])), 1.0, 1e-12);
  const std::vector<PoseRegion> r6 = pose_regions(map, all_cells(map), 6);
  ASSERT_EQ(r6.size(), 3u);
  EXPECT_EQ(r6[0].cell_ids.size(), 3u);
  EXPECT_EQ(r6[1].cell_ids.size(), 1u);  // ties in size: the better grade first
  EXPECT_DOUBLE_EQ(r6[1].best_grade, 0.9);
  EXPECT_GRASPMAP_ERROR(pose_regions(map, all_cells(map), 8), "RegionParams::connectivity");
  PlanParams bad;
  bad.regions.samples = -1;
  EXPECT_GRASPMAP_ERROR(Planner(test::parallel_gripper(), bad), "RegionParams::samples");
  bad.regions.samples = 10;
  bad.regions.min_grade = 1.5;
  EXPECT_GRASPMAP_ERROR(Planner(test::parallel_gripper(), bad), "RegionParams::min_grade");
}

TEST(PoseRegions, SamplesLieInTheRegionAndDependOnlyOnTheSeed) {
  const std::vector<std::vector<int>> nb = orientation_neighbours(72);
  const GraspMap map = handmade_map({{0, 0, 0, 0.5}, {1, 0, 0, 0.7}, {1, 0, nb[0].front(), 0.6}});
  const std::vector<PoseRegion> regions = pose_regions(map, all_cells(map));
  ASSERT_EQ(regions.size(), 1u);
  const RegionSampler sampler(regions[0], map.grid, 7);
  EXPECT_NEAR(sampler.orientation_extent(), M_PI / 6, 1e-15);
  const RegionSampler same(regions[0], map.grid, 7), other(regions[0], map.grid, 8);
  const Eigen::AlignedBox3d box = regions[0].position_bounds;
  double largest_angle = 0;
  for (std::uint64_t i = 0; i < 300; ++i) {
    const Eigen::Isometry3d s = sampler.sample(i);
    EXPECT_TRUE(box.contains(s.translation())) << i;
    EXPECT_TRUE(sampler.contains(s)) << i;
    EXPECT_TRUE(s.matrix() == same.sample(i).matrix());
    EXPECT_FALSE(s.matrix() == other.sample(i).matrix());
    double nearest = 10;
    for (const MapCell& c : map.cells)
      nearest = std::min(nearest,
                         Eigen::AngleAxisd(c.rotation.toRotationMatrix().transpose() * s.linear()).angle());
    largest_angle = std::max(largest_angle, nearest);
  }
  EXPECT_LE(largest_angle, sampler.orientation_extent() + 1e-9);
  EXPECT_GT(largest_angle, 0.5 * sampler.orientation_extent());  // the ball is filled, not only its centre
  Eigen::Isometry3d away = sampler.sample(0);
  away.translation().x() += 0.1;
  // Every cell's voxel ends at x = 0.015; the orientation adds nothing for the sample's own cell.
  const double beyond = away.translation().x() - 0.015;
  EXPECT_GE(sampler.distance(away), beyond - 1e-12);
  EXPECT_LE(sampler.distance(away), beyond + 0.02);
  EXPECT_FALSE(sampler.contains(away));
}

TEST_F(TableBox, RegionSamplesAreMostlyAcceptedTheSameForAnyThreadCount) {
  const std::vector<PoseRegion> all = pose_regions(*map_, all_cells(*map_));
  ASSERT_FALSE(all.empty());
  std::size_t cells = 0;
  for (const PoseRegion& r : all) cells += r.cell_ids.size();
  EXPECT_EQ(cells, map_->cells.size());
  std::vector<PoseRegion> one(all.begin(), all.begin() + std::min<std::size_t>(3, all.size())), two = one;
  const PoseEvaluator e = evaluator();
  grade_region_samples(one, map_->grid, e, 40, 1, 1);
  grade_region_samples(two, map_->grid, e, 40, 1, 2);
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].samples, 40);
    EXPECT_EQ(one[i].samples_accepted, two[i].samples_accepted);
    EXPECT_EQ(std::memcmp(&one[i].sample_mean_grade, &two[i].sample_mean_grade, sizeof(double)), 0);
  }
  // The largest region: a fair share of its samples hold (30-degree turns on the 88-rotation grid).
  EXPECT_GT(one[0].accepted_fraction(), 0.1);
}

TEST_F(TableBox, APrecomputedMapsRegionsAreItsCellsUnderTheConeUngraded) {
  PlanParams p;
  p.regions.enabled = true;
  p.regions.max_regions = 0;
  p.approach_direction = Eigen::Vector3d(0, 0, -1);
  p.approach_cone = 0.6;
  GraspMap map = *map_;
  map.gripper_name = gripper_->name;
  const MapQuery query(map, *gripper_, p);
  PlanResult result;
  query.query(world_from_object(), std::nullopt, {}, result);
  ASSERT_TRUE(result.regions.has_value());
  EXPECT_FALSE(result.regions->graded);
  // The same regions as the map's cells within the cone, found directly.
  std::vector<const MapCell*> within;
  for (const MapCell& c : map.cells)
    if ((world_from_object().linear() * c.rotation.toRotationMatrix().col(2)).z() <= -std::cos(0.6))
      within.push_back(&c);
  const std::vector<PoseRegion> direct = pose_regions(map, within);
  ASSERT_EQ(result.regions->found, direct.size());
  ASSERT_FALSE(direct.empty());
  EXPECT_EQ(result.regions->cells, within.size());
  for (std::size_t i = 0; i < direct.size(); ++i) {
    EXPECT_EQ(result.regions->regions[i].cell_ids, direct[i].cell_ids);
    EXPECT_EQ(result.regions->regions[i].samples, 0);
  }
}

}  // namespace
}  // namespace graspmap
