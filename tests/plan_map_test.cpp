// Planning from a precomputed map (Planner::plan_with_map, MapQuery): a box's map built offline,
// free-floating, placed in a table scene by its pose; the scene's table and clutter reject the
// cells that pass through them, with the contact simulation's own collision code; bad poses.
#include <gtest/gtest.h>

#include <cmath>

#include "analytic_shapes.hpp"
#include "grasp/scene_collision.hpp"
#include "graspmap/error.hpp"
#include "graspmap/map_builder.hpp"
#include "graspmap/map_query.hpp"
#include "graspmap/planner.hpp"
#include "graspmap/queries.hpp"
#include "gripper/gripper_geometry.hpp"
#include "plan_scenes.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

using test::kClutterCenter;
using test::kClutterSize;
using test::kObjectCenter;
using test::kObjectSize;

using test::camera;
using test::quick_plan_params;

// The box alone (closed, centred on its model origin), no support: cells from every side,
// below included.
const GraspMap& box_map() {
  static const GraspMap map = [] {
    const ObjectModel box(test::box_cloud(kObjectSize, 0.004));
    return build_map(box, test::parallel_gripper(), quick_plan_params().map);
  }();
  return map;
}

// The box's model frame placed where the scene's box stands.
Eigen::Isometry3d box_in_scene() { return Eigen::Isometry3d(Eigen::Translation3d(kObjectCenter)); }

bool below_table(const GripperModel& gripper, const Eigen::Isometry3d& world_from_wrist) {
  for (const Eigen::Vector3d& c : test::gripper_corners(gripper, world_from_wrist))
    if (c.z() <= 0) return true;
  return false;
}

TEST(PlanWithMap, GraspsOfAPlacedMapClearTheTableAndTheClutter) {
  const GripperModel gripper = test::parallel_gripper();
  const Cloud scene = test::in_camera_frame(test::table_scene_world(true), camera());
  const PlanResult r =
      Planner(gripper, quick_plan_params()).plan_with_map(scene, camera(), box_map(), box_in_scene());
  ASSERT_FALSE(r.grasps.empty()) << r.hint;
  EXPECT_EQ(r.chosen_by, "object pose");
  EXPECT_LT((r.clusters[std::size_t(r.chosen)].centroid - kObjectCenter).head<2>().norm(), 0.01);
  EXPECT_GT(r.obstacle_points, 0u);
  EXPECT_GT(r.map.outcomes.collision_support, 0);   // cells from below the table
  EXPECT_GT(r.map.outcomes.collision_obstacle, 0);  // cells into the clutter
  EXPECT_TRUE(r.timings.count("query"));
  // The clutter box as an object in the world frame: no grasp's open gripper or corridor holds it.
  ObjectParams world_frame;
  world_frame.input_from_object = Eigen::Matrix4d::Identity();
  const ObjectModel clutter(test::standing_box(kClutterSize, kClutterCenter, 0.004), world_frame);
  const GraspSimulator clutter_sim(clutter, gripper, quick_plan_params().map.simulation);
  for (const PlannedGrasp& g : r.grasps) {
    EXPECT_FALSE(below_table(gripper, g.world_from_wrist)) << g.cell.cell_id;
    EXPECT_FALSE(below_table(gripper, g.world_from_pregrasp)) << g.cell.cell_id;
    EXPECT_TRUE(clutter_sim.open_gripper_fits(g.world_from_wrist)) << g.cell.cell_id;
    EXPECT_TRUE(g.world_from_wrist.isApprox(box_in_scene() * object_from_wrist(g.cell), 1e-12));
  }
  for (std::size_t i = 1; i < r.grasps.size(); ++i) EXPECT_GE(r.grasps[i - 1].score, r.grasps[i].score);
}

TEST(PlanWithMap, WithoutTheSceneTheMapsBestGraspsGoThroughTheTable) {
  // The same query with no table and no obstacles keeps cells below the table: the scene test
  // is what removes them.
  const GripperModel gripper = test::parallel_gripper();
  PlanParams p = quick_plan_params();
  p.k = 100000;
  p.min_distance = 0;
  p.min_angle = 0;
  const MapQuery query(box_map(), gripper, p);
  PlanResult open, placed;
  query.query(box_in_scene(), std::nullopt, {}, open);
  SupportPlane table;  // z = 0, up
  query.query(box_in_scene(), table, {}, placed);
  int through = 0;
  for (const PlannedGrasp& g : open.grasps) through += below_table(gripper, g.world_from_wrist);
  EXPECT_GT(through, 0);
  EXPECT_EQ(placed.map.outcomes.collision_support + std::int64_t(placed.grasps.size()) + placed.counts.twins,
            std::int64_t(open.grasps.size()) + open.counts.twins);
  for (const PlannedGrasp& g : placed.grasps) EXPECT_FALSE(below_table(gripper, g.world_from_wrist));
}

TEST(PlanWithMap, TheSceneTestOfAMapsCellsKeepsExactlyTheCellsOfAMapBuiltWithTheScene) {
  // The box resting on the table (model frame: the table at z = -0.05) with the clutter as
  // obstacle points, against the same map without them, filtered by SceneCollision.
  const GripperModel gripper = test::parallel_gripper();
  const MapParams params = quick_plan_params().map;
  const Cloud box = test::box_cloud(kObjectSize, 0.004);
  ObjectParams resting;
  resting.support = SupportPlane{Eigen::Vector3d::UnitZ(), 0.5 * kObjectSize.z()};
  const GraspMap without = build_map(ObjectModel(box, resting), gripper, params);
  for (const Eigen::Vector3d& p : test::standing_box(kClutterSize, kClutterCenter, 0.004).points)
    resting.obstacles.push_back(p - kObjectCenter);
  const ObjectModel with_model(box, resting);
  const GraspMap with = build_map(with_model, gripper, params);
  ASSERT_GT(with.outcomes.collision_obstacle, 0);
  const GripperGeometry geometry(gripper);
  const SceneCollision scene(geometry, params.simulation, std::nullopt, with_model.obstacles(),
                             with_model.spacing(),
                             GraspSimulator(with_model, gripper, params.simulation).point_margin());
  std::vector<std::int64_t> kept, expected;
  for (const MapCell& c : without.cells)
    if (scene.grasp(object_from_wrist(c), c.finger_travel) == CollisionCause::None) kept.push_back(c.cell_id);
  for (const MapCell& c : with.cells) expected.push_back(c.cell_id);
  EXPECT_LT(kept.size(), without.cells.size());
  EXPECT_EQ(kept, expected);
}

TEST(PlanWithMap, PosesThatAreNotRotationsAreRefused) {
  const Cloud scene = test::in_camera_frame(test::table_scene_world(true), camera());
  const Planner planner(test::parallel_gripper(), quick_plan_params());
  Eigen::Isometry3d scaled = box_in_scene();
  scaled.linear() *= 1.01;
  EXPECT_GRASPMAP_ERROR(planner.plan_with_map(scene, camera(), box_map(), scaled), "world_from_model",
                        "not a rigid transform");
  Eigen::Isometry3d mirrored = box_in_scene();
  mirrored.linear().col(0) *= -1;
  EXPECT_GRASPMAP_ERROR(planner.plan_with_map(scene, camera(), box_map(), mirrored), "world_from_model",
                        "determinant +1");
  const MapQuery query(box_map(), test::parallel_gripper(), quick_plan_params());
  PlanResult r;
  EXPECT_GRASPMAP_ERROR(query.query(scaled, std::nullopt, {}, r), "world_from_object",
                        "not a rigid transform");
  GripperModel three = test::parallel_gripper();
  three.fingers.push_back(three.fingers[0]);
  EXPECT_GRASPMAP_ERROR(MapQuery(box_map(), three, quick_plan_params()), "fingers");
}

}  // namespace
}  // namespace graspmap
