// The planner on synthetic table scenes: the table and the clusters found, the object chosen,
// clutter and table as obstacles, the approach cone, non-maximum suppression and finger-swapped
// twins, determinism, and the errors on bad scenes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "analytic_shapes.hpp"
#include "graspmap/error.hpp"
#include "graspmap/grasp.hpp"
#include "graspmap/planner.hpp"
#include "plan_scenes.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

using test::kClutterCenter;
using test::kClutterSize;
using test::kObjectCenter;

using test::camera;
using test::quick_plan_params;

PlanResult plan_scene(bool clutter, const PlanParams& params) {
  const Cloud scene = test::in_camera_frame(test::table_scene_world(clutter), camera());
  return Planner(test::parallel_gripper(), params).plan(scene, camera());
}

using test::same_bits;

double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

TEST(Planner, FindsTheTableAndBothBoxesAndChoosesTheOneNearestTheCamera) {
  const Cloud scene = test::in_camera_frame(test::table_scene_world(true), camera());
  const PlanResult r = Planner(test::parallel_gripper(), quick_plan_params()).segment(scene, camera());
  EXPECT_NEAR(std::abs(r.table.normal.z()), 1.0, 1e-6);
  EXPECT_GT(r.table.normal.z(), 0);  // toward the camera
  EXPECT_NEAR(r.table.offset, 0.0, 1e-3);
  ASSERT_EQ(r.clusters.size(), 2u);
  int nearest = -1;
  for (const SceneCluster& c : r.clusters) {
    EXPECT_TRUE(c.on_table) << c.id;
    if (nearest < 0 || c.camera_distance < r.clusters[std::size_t(nearest)].camera_distance) nearest = c.id;
  }
  EXPECT_EQ(r.chosen, nearest);
  EXPECT_EQ(r.chosen_by, "nearest the camera");
  const SceneCluster& chosen = r.clusters[std::size_t(r.chosen)];
  EXPECT_LT((chosen.centroid - kObjectCenter).head<2>().norm(), 0.01);
  EXPECT_NEAR(chosen.extent.z(), 0.10, 0.01);
  EXPECT_GT(chosen.height, 0.0);  // its lowest ring lies within the plane distance: a table point
  EXPECT_LT(chosen.height, 0.01);
}

TEST(Planner, PickAndClusterIdChooseTheOtherBox) {
  const Cloud scene = test::in_camera_frame(test::table_scene_world(true), camera());
  PlanParams p = quick_plan_params();
  p.pick = kClutterCenter + Eigen::Vector3d(0, 0, 0.05);
  const PlanResult by_pick = Planner(test::parallel_gripper(), p).segment(scene, camera());
  EXPECT_EQ(by_pick.chosen_by, "pick");
  EXPECT_LT((by_pick.clusters[std::size_t(by_pick.chosen)].centroid - kClutterCenter).head<2>().norm(), 0.01);
  p.pick.reset();
  p.cluster = by_pick.chosen;
  EXPECT_EQ(Planner(test::parallel_gripper(), p).segment(scene, camera()).chosen, by_pick.chosen);
  p.cluster = 2;
  EXPECT_GRASPMAP_ERROR(Planner(test::parallel_gripper(), p).segment(scene, camera()), "no cluster 2");
}

TEST(Planner, GraspsClearTheClutterAndTheTable) {
  const PlanParams params = quick_plan_params();
  const PlanResult r = plan_scene(true, params);
  ASSERT_FALSE(r.grasps.empty()) << r.hint;
  EXPECT_GT(r.obstacle_points, 0u);
  EXPECT_GT(r.map.outcomes.collision_obstacle, 0);
  EXPECT_GT(r.map.outcomes.collision_support, 0);
  // The clutter box alone, as an object in the world frame: no grasp's open gripper or approach
  // corridor holds any of its points.
  ObjectParams world_frame;
  world_frame.input_from_object = Eigen::Matrix4d::Identity();
  const Cloud clutter = test::standing_box(kClutterSize, kClutterCenter, 0.004);
  const ObjectModel clutter_model(clutter, world_frame);
  const GripperModel gripper = test::parallel_gripper();
  const GraspSimulator clutter_sim(clutter_model, gripper, params.map.simulation);
  for (const PlannedGrasp& g : r.grasps) {
    EXPECT_TRUE(clutter_sim.open_gripper_fits(g.world_from_wrist)) << g.cell.cell_id;
    for (const Eigen::Isometry3d& pose : {g.world_from_wrist, g.world_from_pregrasp})
      for (const Eigen::Vector3d& c : test::gripper_corners(gripper, pose))
        EXPECT_GT(c.z(), 0.0) << g.cell.cell_id;
    EXPECT_NEAR((g.world_from_retreat.translation() - g.world_from_wrist.translation()).z(),
                params.retreat_distance, 1e-9);
    EXPECT_NEAR((g.world_from_wrist.translation() - g.world_from_pregrasp.translation()).dot(g.approach),
                params.map.simulation.approach_clearance, 1e-9);
    EXPECT_TRUE(g.camera_from_wrist.isApprox(camera().inverse() * g.world_from_wrist, 1e-9));
    EXPECT_LE(g.opening_width, 0.085 + 1e-6);
  }
  // Without the clutter there are more grasps on the same object, some of them where the clutter was.
  const PlanResult free = plan_scene(false, params);
  EXPECT_EQ(free.map.outcomes.collision_obstacle, 0);
  EXPECT_GT(free.map.counts.cells_graspable, r.map.counts.cells_graspable);
}

TEST(Planner, ApproachConeAndMaxWidthAreRespected) {
  PlanParams p = quick_plan_params();
  p.approach_direction = Eigen::Vector3d(0, 0, -2);  // top-down, not normalised
  p.approach_cone = 30 * M_PI / 180;
  p.max_width = 0.052;
  const PlanResult r = plan_scene(true, p);
  ASSERT_FALSE(r.grasps.empty()) << r.hint;
  EXPECT_GT(r.counts.outside_cone, 0);
  for (const PlannedGrasp& g : r.grasps) {
    EXPECT_GE(-g.approach.z(), std::cos(p.approach_cone) - 1e-12);
    EXPECT_LE(g.opening_width, p.max_width);
  }
  p.approach_direction = Eigen::Vector3d(0, 0, 1);  // from below the table: nothing
  p.approach_cone = 10 * M_PI / 180;
  const PlanResult none = plan_scene(true, p);
  EXPECT_TRUE(none.grasps.empty());
  EXPECT_NE(none.hint.find("approach_cone"), std::string::npos) << none.hint;
}

TEST(Planner, SuppressionSpacesTheGraspsAndCountsTwinsOnce) {
  PlanParams p = quick_plan_params();
  p.min_distance = 0.02;
  p.min_angle = 30 * M_PI / 180;
  const PlanResult r = plan_scene(false, p);
  ASSERT_GT(r.grasps.size(), 1u);
  const Eigen::Matrix3d half_turn = Eigen::Vector3d(-1, -1, 1).asDiagonal();
  for (std::size_t a = 0; a < r.grasps.size(); ++a) {
    if (a > 0) {
      EXPECT_GE(r.grasps[a - 1].score, r.grasps[a].score);
    }
    for (std::size_t b = 0; b < a; ++b) {
      const Eigen::Matrix3d ra = r.grasps[a].world_from_wrist.linear(),
                            rb = r.grasps[b].world_from_wrist.linear();
      const double d = (r.grasps[a].tcp - r.grasps[b].tcp).norm();
      EXPECT_TRUE(d >= p.min_distance ||
                  (angle_between(ra, rb) >= p.min_angle && angle_between(ra, rb * half_turn) >= p.min_angle))
          << a << " " << b;
    }
  }
  // Suppression off: finger-swapped twins (same TCP, half a turn about the approach) still once.
  p.min_distance = 0;
  p.min_angle = 0;
  p.k = 100000;
  const PlanResult all = plan_scene(false, p);
  EXPECT_GT(all.counts.twins, 0);
  EXPECT_EQ(all.counts.suppressed, 0);
  EXPECT_EQ(std::int64_t(all.grasps.size()) + all.counts.twins, all.counts.map_grasps);
  for (std::size_t a = 0; a < all.grasps.size(); ++a)
    for (std::size_t b = 0; b < a; ++b) {
      const auto& ga = all.grasps[a];
      const auto& gb = all.grasps[b];
      if ((ga.tcp - gb.tcp).norm() > 1e-9) continue;
      EXPECT_GT(angle_between(ga.world_from_wrist.linear(), gb.world_from_wrist.linear() * half_turn), 1e-6);
    }
}

TEST(Planner, SameGraspsForAnyThreadCount) {
  PlanParams p = quick_plan_params();
  p.map.threads = 1;
  const PlanResult one = plan_scene(true, p);
  p.map.threads = 2;
  const PlanResult two = plan_scene(true, p);
  ASSERT_EQ(one.grasps.size(), two.grasps.size());
  for (std::size_t i = 0; i < one.grasps.size(); ++i) {
    EXPECT_EQ(one.grasps[i].cell.cell_id, two.grasps[i].cell.cell_id);
    EXPECT_TRUE(same_bits(one.grasps[i].cell.measures, two.grasps[i].cell.measures));
    EXPECT_EQ(one.grasps[i].world_from_wrist.matrix(), two.grasps[i].world_from_wrist.matrix());
  }
  EXPECT_EQ(one.map.outcomes.collision_obstacle, two.map.outcomes.collision_obstacle);
  EXPECT_EQ(one.map.outcomes.graspable, two.map.outcomes.graspable);
}

TEST(Planner, BadScenesAndPosesGiveOneClearError) {
  const Planner planner(test::parallel_gripper(), quick_plan_params());
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  Cloud box_only = test::standing_box({0.03, 0.03, 0.03}, kObjectCenter, 0.004);  // faces under 200 points
  box_only.source = "box.pcd";
  EXPECT_GRASPMAP_ERROR(planner.plan(box_only, identity), "box.pcd: no table plane");
  Cloud table_only;
  const Cloud scene = test::table_scene_world(false);
  for (const Eigen::Vector3d& q : scene.points)
    if (q.z() == 0) table_only.points.push_back(q), table_only.normals.emplace_back(0, 0, 1);
  EXPECT_GRASPMAP_ERROR(planner.plan(table_only, identity), "no cluster off the table plane");
  Eigen::Isometry3d scaled = identity;
  scaled.linear() *= 1.1;
  EXPECT_GRASPMAP_ERROR(planner.plan(test::table_scene_world(false), scaled),
                        "world_from_camera: not a rigid transform");
  PlanParams bad = quick_plan_params();
  bad.approach_direction = Eigen::Vector3d::Zero();
  EXPECT_GRASPMAP_ERROR(Planner(test::parallel_gripper(), bad), "PlanParams::approach_direction");
  bad = quick_plan_params();
  bad.k = 0;
  EXPECT_GRASPMAP_ERROR(Planner(test::parallel_gripper(), bad), "PlanParams::k: must be > 0");
}

TEST(Planner, ObstaclePointsOnlyBlock) {
  // A map with obstacle points holds a subset of the cells of the map without, with the same values.
  const GripperModel gripper = test::parallel_gripper();
  MapParams mp;
  mp.resolution = 0.01;
  mp.orientations = 72;
  const Cloud box = test::box_cloud({0.05, 0.05, 0.1}, 0.004);
  ObjectParams plain;
  plain.input_from_object = Eigen::Matrix4d::Identity();
  ObjectParams blocked = plain;
  blocked.obstacles = test::box_cloud(kClutterSize, 0.004, {0.075, 0, 0}).points;
  const GraspMap a = build_map(ObjectModel(box, plain), gripper, mp);
  const GraspMap b = build_map(ObjectModel(box, blocked), gripper, mp);
  EXPECT_LT(b.cells.size(), a.cells.size());
  EXPECT_GT(b.outcomes.collision_obstacle, 0);
  EXPECT_EQ(a.outcomes.collision_obstacle, 0);
  EXPECT_EQ(b.outcomes.graspable, std::int64_t(b.cells.size()));
  std::size_t j = 0;
  for (const MapCell& c : b.cells) {
    while (j < a.cells.size() && a.cells[j].cell_id < c.cell_id) ++j;
    ASSERT_LT(j, a.cells.size());
    ASSERT_EQ(a.cells[j].cell_id, c.cell_id);
    EXPECT_TRUE(same_bits(a.cells[j].measures, c.measures));
  }
  // Obstacles far away change nothing.
  ObjectParams far = plain;
  far.obstacles = test::box_cloud(kClutterSize, 0.004, {2, 0, 0}).points;
  const GraspMap c = build_map(ObjectModel(box, far), gripper, mp);
  ASSERT_EQ(c.cells.size(), a.cells.size());
  for (std::size_t i = 0; i < a.cells.size(); ++i)
    EXPECT_TRUE(same_bits(c.cells[i].measures, a.cells[i].measures));
}

TEST(SegmentScene, ListsEveryClusterAndSegmentObjectStillKeepsTheLargest) {
  const Cloud scene = test::table_scene_world(true);
  const SceneSegments s = segment_scene(scene, SegmentParams{});
  ASSERT_EQ(s.clusters.size(), 2u);
  const Cloud largest = segment_object(scene, SegmentParams{});
  EXPECT_EQ(largest.points.size(), std::max(s.clusters[0].size(), s.clusters[1].size()));
  EXPECT_EQ(s.plane_points.size() + s.clusters[0].size() + s.clusters[1].size(), scene.points.size());
}

}  // namespace
}  // namespace graspmap
