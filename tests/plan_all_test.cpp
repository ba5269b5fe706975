// Planner::plan_all: every cluster on the table planned in turn, each as --cluster N would, the
// others its obstacles.
#include <gtest/gtest.h>

#include "analytic_shapes.hpp"
#include "graspmap/planner.hpp"
#include "plan_scenes.hpp"

namespace graspmap {
namespace {

TEST(PlanAll, PlansEveryClusterOnTheTableAsItsClusterIdWould) {
  const PlanParams p = test::quick_plan_params(10);
  const Eigen::Isometry3d camera = test::camera_looking_at_origin({-0.3, -0.4, 0.5});
  const Cloud scene = test::in_camera_frame(test::table_scene_world(true), camera);
  const std::vector<PlanResult> all = Planner(test::parallel_gripper(), p).plan_all(scene, camera);
  ASSERT_EQ(all.size(), 2u);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const PlanResult& r = all[i];
    EXPECT_EQ(r.chosen, int(i));
    EXPECT_EQ(r.chosen_by, "every cluster on the table");
    ASSERT_FALSE(r.grasps.empty()) << r.hint;
    EXPECT_GT(r.obstacle_points, 0u);  // the other box
    const Eigen::Vector3d centroid = r.clusters[i].centroid;
    for (const PlannedGrasp& g : r.grasps) EXPECT_LT((g.tcp - centroid).head<2>().norm(), 0.035);
    // the same as planning that cluster alone
    PlanParams one = p;
    one.cluster = int(i);
    const PlanResult alone = Planner(test::parallel_gripper(), one).plan(scene, camera);
    ASSERT_EQ(alone.grasps.size(), r.grasps.size());
    for (std::size_t k = 0; k < r.grasps.size(); ++k)
      EXPECT_EQ(alone.grasps[k].cell.cell_id, r.grasps[k].cell.cell_id);
    EXPECT_GE(r.timings.at("total"), r.timings.at("segmentation"));
  }
}

}  // namespace
}  // namespace graspmap
