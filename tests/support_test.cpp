// The support plane: choosing it, the upright object frame, the gripper, its approach corridor
// and its closing pads against it, and the plane in map files.
#include <gtest/gtest.h>

#include "analytic_shapes.hpp"
#include "graspmap/grasp.hpp"
#include "graspmap/map_builder.hpp"
#include "graspmap/map_io.hpp"
#include "graspmap/preprocess.hpp"
#include "graspmap/support.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

using test::box_cloud;
using test::parallel_gripper;
using test::top_down_pose;
using V3 = Eigen::Vector3d;

// ------------------------------------------------------------------------------ choose_support

TEST(ChooseSupport, AutoRestsACompleteObjectOnItsLowestPointAlongUp) {
  const Cloud box = box_cloud({0.04, 0.06, 0.08}, 0.004, V3(0.1, 0.2, 0.3));
  const auto plane = choose_support(box, SupportParams{});
  ASSERT_TRUE(plane);
  EXPECT_EQ(plane->normal, V3::UnitZ());
  EXPECT_NEAR(plane->offset, -(0.3 - 0.04), 1e-12);  // the plane z = 0.26
  for (const V3& p : box.points) EXPECT_GE(plane->height(p), -1e-12);

  SupportParams sideways;
  sideways.up = V3(0, -2, 0);  // normalised: the object lies on its +y face
  const auto side = choose_support(box, sideways);
  ASSERT_TRUE(side);
  EXPECT_NEAR((side->normal - V3(0, -1, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR(side->height(V3(0, 0.2 + 0.03, 0)), 0, 1e-12);
}

TEST(ChooseSupport, ExplicitHeightsAndPlanesNoneAndTheSegmentedTable) {
  const Cloud box = box_cloud({0.04, 0.06, 0.08}, 0.004);
  SupportParams p;
  p.mode = SupportMode::None;
  EXPECT_FALSE(choose_support(box, p));
  p.mode = SupportMode::Height;
  p.height = -0.05;
  auto plane = choose_support(box, p);
  ASSERT_TRUE(plane);
  EXPECT_NEAR(plane->height(V3(0, 0, -0.05)), 0, 1e-15);
  EXPECT_EQ(plane->normal, V3::UnitZ());
  p.mode = SupportMode::Plane;
  p.plane = Eigen::Vector4d(0, 0, 2, 0.1);  // 2z + 0.1 = 0: z = -0.05, scaled to a unit normal
  plane = choose_support(box, p);
  ASSERT_TRUE(plane);
  EXPECT_EQ(plane->normal, V3::UnitZ());
  EXPECT_NEAR(plane->offset, 0.05, 1e-15);
  // Auto prefers the table a segmentation found.
  const SupportPlane table{V3(0, 1, 0), 0.5};
  p.mode = SupportMode::Auto;
  plane = choose_support(box, p, table);
  ASSERT_TRUE(plane);
  EXPECT_EQ(plane->normal, table.normal);
  EXPECT_EQ(plane->offset, table.offset);
}

TEST(ChooseSupport, AutoGivesNoSupportForACameraFrameView) {
  Cloud view = box_cloud({0.04, 0.06, 0.08}, 0.004, V3(0, 0, 0.6));  // 0.6 m in front of the camera
  view.from_mesh = false;
  view.viewpoint = V3::Zero();  // below the lowest point along +z: not an upright frame
  EXPECT_FALSE(choose_support(view, SupportParams{}));
  view.viewpoint = V3(0, -0.5, 1.0);  // a sensor above the object: its lowest point is the support
  const auto plane = choose_support(view, SupportParams{});
  ASSERT_TRUE(plane);
  EXPECT_NEAR(plane->offset, -(0.6 - 0.04), 1e-12);
}

TEST(ChooseSupport, RefusesBadPlanesAndAnObjectBelowItsSupport) {
  Cloud box = box_cloud({0.04, 0.06, 0.08}, 0.004);
  box.source = "box.ply";
  SupportParams p;
  p.up = V3::Zero();
  EXPECT_GRASPMAP_ERROR(choose_support(box, p), "SupportParams::up", "non-zero");
  p.up = V3(0, std::nan(""), 1);
  EXPECT_GRASPMAP_ERROR(choose_support(box, p), "SupportParams::up");
  p = SupportParams{};
  p.mode = SupportMode::Plane;
  p.plane = Eigen::Vector4d(0, 0, 0, 1);
  EXPECT_GRASPMAP_ERROR(choose_support(box, p), "SupportParams::plane", "non-zero");
  p.plane = Eigen::Vector4d(0, 0, 1, INFINITY);
  EXPECT_GRASPMAP_ERROR(choose_support(box, p), "SupportParams::plane");
  p.mode = SupportMode::Height;
  p.height = std::nan("");
  EXPECT_GRASPMAP_ERROR(choose_support(box, p), "SupportParams::height", "finite");
  p.height = 0.01;  // above the centroid (0): the box cannot rest on it
  EXPECT_GRASPMAP_ERROR(choose_support(box, p), "box.ply: ", "centroid lies 0.01 m below the support");
}

TEST(SupportPlane, TransformedKeepsEveryPointsHeight) {
  const SupportPlane a{V3(1, 2, 2) / 3.0, -0.2};
  Eigen::Isometry3d b_from_a = Eigen::Isometry3d::Identity();
  b_from_a.linear() = Eigen::AngleAxisd(0.7, V3(0.3, -1, 0.2).normalized()).toRotationMatrix();
  b_from_a.translation() = V3(0.4, -0.1, 0.25);
  const SupportPlane b = a.transformed(b_from_a);
  for (const V3& p : {V3(0, 0, 0), V3(0.1, -0.3, 0.2), V3(-1, 2, 0.5)})
    EXPECT_NEAR(b.height(b_from_a * p), a.height(p), 1e-14);
}

// ------------------------------------------------------------------------------ the object frame

TEST(SupportFrame, ObjectFrameZIsTheSupportNormal) {
  Cloud box = box_cloud({0.04, 0.06, 0.08}, 0.004);
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(0.4, V3(1, 1, 0).normalized()).toRotationMatrix();
  for (auto& p : box.points) p = tilt * p + V3(0.3, 0, 0.1);
  for (auto& n : box.normals) n = tilt * n;
  ObjectParams params;
  params.support = SupportPlane{tilt * V3::UnitZ(), 0};
  params.support->offset = -params.support->normal.dot(tilt * V3(0, 0, -0.04) + V3(0.3, 0, 0.1));
  const ObjectModel object(box, params);
  ASSERT_TRUE(object.support());
  EXPECT_NEAR((object.support()->normal - V3::UnitZ()).norm(), 0, 1e-12);
  EXPECT_NEAR(object.support()->offset, 0.04, 1e-12);  // the box's bottom, 4 cm below its centroid
  const Eigen::Matrix3d R = object.input_from_object().linear();
  EXPECT_NEAR((R.col(2) - params.support->normal).norm(), 0, 1e-12);
  EXPECT_NEAR(R.determinant(), 1, 1e-12);
  for (std::size_t i = 0; i < box.points.size(); ++i)
    EXPECT_NEAR(object.support()->height(object.points()[i]), params.support->height(box.points[i]), 1e-12);
}

TEST(SupportFrame, AnUprightInputKeepsItsFrameBitForBit) {
  const Cloud box = box_cloud({0.04, 0.06, 0.08}, 0.004, V3(0.01, 0.02, 0.03));
  ObjectParams upright;
  upright.support = SupportPlane{V3::UnitZ(), 0.01};
  const ObjectModel with(box, upright), without(box);
  EXPECT_EQ(with.points(), without.points());
  EXPECT_EQ(with.normals(), without.normals());
  EXPECT_TRUE(with.input_from_object().isApprox(without.input_from_object(), 0));
  EXPECT_FALSE(without.support());
}

// ------------------------------------------------------------------------------ the simulation

class SupportedBox : public ::testing::Test {
 protected:
  // 40 x 60 x 80 mm box centred at the origin, resting on the plane z = -0.04.
  Cloud cloud = box_cloud({0.04, 0.06, 0.08}, 0.002);
  GripperModel gripper = parallel_gripper();
  SimulationWorkspace ws;
  GraspResult result;

  GraspStatus status(const Eigen::Isometry3d& pose, bool supported, double clearance = 0.05) {
    ObjectParams params;
    if (supported) params.support = SupportPlane{V3::UnitZ(), 0.04};
    const ObjectModel object(cloud, params);
    SimulationParams sim;
    sim.approach_clearance = clearance;
    GraspSimulator(object, gripper, sim).simulate(pose, ws, result);
    return result.status;
  }
};

// The wrist looking along object +y (approach), finger 1 closing along +x, tilted up by `tilt`.
Eigen::Isometry3d side_pose(const V3& position, double tilt = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const V3 z(0, std::cos(tilt), std::sin(tilt)), x(1, 0, 0);
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = position;
  return T;
}

TEST_F(SupportedBox, FromAboveItHolds) {
  EXPECT_EQ(status(top_down_pose({0, 0, 0.06}), true), GraspStatus::Grasp);
}

TEST_F(SupportedBox, FromBelowTheSupportItIsACollision) {
  Eigen::Isometry3d from_below = Eigen::Isometry3d::Identity();  // wrist z = object +z
  from_below.translation() = V3(0, 0, -0.06);
  EXPECT_EQ(status(from_below, false), GraspStatus::Grasp);
  EXPECT_EQ(status(from_below, true), GraspStatus::Collision);
}

TEST_F(SupportedBox, ASideGraspMustKeepThePalmAboveTheTable) {
  // The palm spans 25 mm either side of the wrist along object z (wrist y = -object z): with the
  // 2 mm margin its centre must be more than 13 mm below the box's centre... above z = -0.013.
  EXPECT_EQ(status(side_pose({0, -0.06, 0.0}), true), GraspStatus::Grasp);
  EXPECT_EQ(status(side_pose({0, -0.06, -0.012}), true), GraspStatus::Grasp);
  EXPECT_EQ(status(side_pose({0, -0.06, -0.014}), true), GraspStatus::Collision);
  EXPECT_EQ(status(side_pose({0, -0.06, -0.014}), false), GraspStatus::Grasp);
}

TEST_F(SupportedBox, AnApproachFromBelowNeedsItsCorridorAboveTheTable) {
  // Tilted 30 degrees up, far from the box: the palm's lowest point is 0.04165 m below the wrist,
  // 8.35 mm above the table at z = 0.01; backing out 5 cm lowers it by 25 mm, into the table.
  const Eigen::Isometry3d pose = side_pose({0, -0.2, 0.01}, M_PI / 6);
  EXPECT_EQ(status(pose, true, 0.0), GraspStatus::TooFewContacts);
  EXPECT_EQ(status(pose, true, 0.01), GraspStatus::TooFewContacts);  // 5 mm lower: still clear
  EXPECT_EQ(status(pose, true, 0.05), GraspStatus::Collision);
  EXPECT_EQ(status(pose, false, 0.05), GraspStatus::TooFewContacts);
}

TEST_F(SupportedBox, TheCorridorMustBeFreeOfObjectPoints) {
  // A shelf 20 mm above the palm's back (the palm spans z in [0.06, 0.10] for this pose).
  for (double x = -0.03; x <= 0.03; x += 0.004)
    for (double y = -0.03; y <= 0.03; y += 0.004) {
      cloud.points.emplace_back(x, y, 0.12);
      cloud.normals.emplace_back(0, 0, -1);
    }
  ObjectParams params;
  params.input_from_object = Eigen::Matrix4d::Identity();
  const ObjectModel object(cloud, params);
  SimulationParams sim;
  sim.approach_clearance = 0.01;  // the corridor ends at z = 0.11 (+ 2 mm margin)
  GraspSimulator(object, gripper, sim).simulate(top_down_pose({0, 0, 0.06}), ws, result);
  EXPECT_EQ(result.status, GraspStatus::Grasp);
  sim.approach_clearance = 0.05;
  GraspSimulator(object, gripper, sim).simulate(top_down_pose({0, 0, 0.06}), ws, result);
  EXPECT_EQ(result.status, GraspStatus::Collision);
}

TEST_F(SupportedBox, PadsThatWouldCloseIntoTheTableAreACollision) {
  // Away from the box, the closing axis tilted 0.5 rad down toward finger 1's travel. Finger 1
  // may travel 0.12 m, so its pad ends 27 mm beyond finger 2's open pad (the open gripper's
  // lowest part), 27 mm x sin(0.5) = 12.9 mm lower; with its own 42.5 mm it ends between them.
  ObjectParams params;
  params.support = SupportPlane{V3::UnitZ(), 0.04};
  const ObjectModel object(cloud, params);
  SimulationParams sim;
  sim.approach_clearance = 0;
  GripperModel long_travel = parallel_gripper(0.085, Closing::Independent);
  long_travel.fingers[0].travel = 0.12;
  const GraspSimulator normal(object, parallel_gripper(0.085, Closing::Independent), sim),
      dipping(object, long_travel, sim);
  Eigen::Isometry3d pose = Eigen::AngleAxisd(0.5, V3::UnitY()) * top_down_pose(V3::Zero());
  double lowest_fit = INFINITY;
  for (double h = 0.2; h > -0.1; h -= 0.0005) {
    pose.translation() = V3(0.5, 0, h);
    if (!normal.open_gripper_fits(pose)) break;
    lowest_fit = h;
  }
  ASSERT_TRUE(std::isfinite(lowest_fit));
  pose.translation() = V3(0.5, 0, lowest_fit);
  normal.simulate(pose, ws, result);
  EXPECT_EQ(result.status, GraspStatus::TooFewContacts);
  dipping.simulate(pose, ws, result);
  EXPECT_EQ(result.status, GraspStatus::Collision);
  pose.translation().z() += 0.014;  // high enough for the dip
  dipping.simulate(pose, ws, result);
  EXPECT_EQ(result.status, GraspStatus::TooFewContacts);
}

// ------------------------------------------------------------------------------ maps and files

TEST_F(SupportedBox, MapsKeepNoCellThroughTheSupportAndStoreIt) {
  ObjectParams params;
  params.support = SupportPlane{V3::UnitZ(), 0.04};
  const ObjectModel object(cloud, params);
  MapParams mp;
  mp.resolution = 0.01;
  mp.orientations = 72;
  const GraspMap map = build_map(object, gripper, mp);
  ASSERT_TRUE(map.support);
  EXPECT_EQ(map.support->normal, V3::UnitZ());
  EXPECT_EQ(map.parameters.at("approach_clearance"), 0.05);
  ASSERT_FALSE(map.cells.empty());
  const GraspMap free_map = build_map(ObjectModel(cloud), gripper, mp);
  EXPECT_LT(map.cells.size(), free_map.cells.size());
  for (const MapCell& c : map.cells) {
    // The palm face lies above the table, and no wrist looks up from below it.
    EXPECT_GT(c.position.z(), -0.04);
    EXPECT_LT((c.rotation * V3::UnitZ()).z(), 0.5) << c.cell_id;
  }
  test::TempDir dir;
  write_map(map, dir.file("m.h5"));
  const GraspMap back = read_map(dir.file("m.h5"));
  ASSERT_TRUE(back.support);
  EXPECT_EQ(back.support->normal, map.support->normal);
  EXPECT_EQ(back.support->offset, map.support->offset);
  write_map(free_map, dir.file("free.h5"));
  EXPECT_FALSE(read_map(dir.file("free.h5")).support);
  GraspMap bad = map;
  bad.support->normal = V3(0, 0, 2);
  EXPECT_GRASPMAP_ERROR(write_map(bad, dir.file("bad.h5")), "bad.h5", "support plane");
}

// ------------------------------------------------------------------------------ segmentation

TEST(SupportSegment, TheSegmentedTableIsTheSupportWithItsNormalTowardTheObject) {
  // A table z = 0.5 (seen from a camera above it) and a box standing on it; the RANSAC plane's
  // sign is arbitrary, the support's normal must point up, toward the box.
  Cloud scene;
  for (int i = 0; i <= 60; ++i)
    for (int j = 0; j <= 60; ++j) {
      scene.points.emplace_back(-0.15 + i * 0.005, -0.15 + j * 0.005, 0.5);
      scene.normals.emplace_back(0, 0, 1);
    }
  const Cloud box = box_cloud({0.04, 0.04, 0.06}, 0.004, V3(0, 0, 0.5 + 0.03));
  for (std::size_t i = 0; i < box.points.size(); ++i)
    if (box.points[i].z() > 0.505) {
      scene.points.push_back(box.points[i]);
      scene.normals.push_back(box.normals[i]);
    }
  scene.viewpoint = V3(0, -0.3, 1.2);
  SupportPlane table;
  const Cloud object = segment_object(scene, SegmentParams{}, &table);
  EXPECT_NEAR((table.normal - V3::UnitZ()).norm(), 0, 1e-6);
  EXPECT_NEAR(table.height(V3(0.1, -0.1, 0.5)), 0, 1e-6);
  for (const V3& p : object.points) EXPECT_GT(table.height(p), 0);

  ObjectInputParams in;
  in.segment = true;
  const ObjectModel model = prepare_object(scene, in);
  ASSERT_TRUE(model.support());
  EXPECT_NEAR((model.support()->normal - V3::UnitZ()).norm(), 0, 1e-6);
  EXPECT_NEAR((model.input_from_object().linear().col(2) - V3::UnitZ()).norm(), 0, 1e-6);
  in.support.mode = SupportMode::None;
  EXPECT_FALSE(prepare_object(scene, in).support());
}

}  // namespace
}  // namespace graspmap
