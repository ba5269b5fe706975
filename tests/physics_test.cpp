// The MuJoCo grasp trial (include/graspmap/physics.hpp, docs/validation.md): analytic objects
// whose outcome is known, determinism, infeasible placements, the generated MJCF, the object
// geometry builders and their errors, the inertia helpers, and the real soup can hulls.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "analytic_shapes.hpp"
#include "geometry/convex_solid.hpp"
#include "graspmap/gripper.hpp"
#include "graspmap/gripper_io.hpp"
#include "graspmap/physics.hpp"
#include "physics/physics_overlap.hpp"
#include "physics_protocols.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

using test::box_corners;
using test::box_object;
using test::describe;
using test::short_protocol;

using test::parallel_gripper;
using test::top_down_pose;

/// A sphere centred at the origin as one convex hull of n Fibonacci points on it.
ObjectGeometry sphere_object(double radius, int n) {
  ObjectGeometry g;
  g.hulls.push_back(test::sphere_cloud(radius, n).points);
  g.source = "test sphere";
  return g;
}

// Narrow side (x) 4 cm, well inside the 8.5 cm aperture of parallel_gripper(); 6 cm tall, so a
// top-down wrist 3.5 cm above the centre has its palm face 5 mm above the top and the pads
// (centred 4 cm in front of the palm face) 5 mm below the middle of the side faces.
const Eigen::Vector3d kBox(0.04, 0.06, 0.06);
const Eigen::Vector3d kSquareWrist(0, 0, 0.035);

/// Simulated length of the whole protocol after closing (lift, hold, six shake axes).
double after_close(const PhysicsParams& p) {
  return p.lift_time + p.hold_time + 6 * p.shake_cycles / p.shake_frequency;
}

// ---------------------------------------------------------------------------------------------
// Outcomes on analytic objects

TEST(PhysicsTrial, BoxGraspedSquarelyAcrossItsNarrowSideSucceeds) {
  const PhysicsParams params;
  const PhysicsTrial trial(box_object(kBox), parallel_gripper(), params);
  TrialWorkspace ws;
  const TrialResult r = trial.run(top_down_pose(kSquareWrist), ws);
  EXPECT_EQ(r.outcome, TrialOutcome::Success) << describe(r);
  EXPECT_TRUE(r.success());
  EXPECT_TRUE(r.detail.empty());
  EXPECT_EQ(r.pads_in_contact, 2);
  EXPECT_LT(r.slip, 0.005) << "a firm grasp should hardly move in the fingers";
  // The whole protocol ran: closing (the pads travel 2.25 cm at 0.1 m/s) plus everything after.
  EXPECT_GT(r.sim_time, after_close(params) + 0.2);
  EXPECT_LT(r.sim_time, after_close(params) + params.close_time_max);
}

TEST(PhysicsTrial, EdgeGraspWithAMillimetreOfPadOverlapFails) {
  const PhysicsTrial trial(box_object(kBox), parallel_gripper(), PhysicsParams{});
  TrialWorkspace ws;
  // The pads are 2 cm wide (object y): only their inner millimetre overlaps the box, whose side
  // faces end at y = 3 cm.
  const TrialResult r = trial.run(top_down_pose({0, 0.5 * kBox.y() + 0.01 - 0.001, 0.035}), ws);
  EXPECT_FALSE(r.success()) << describe(r);
  EXPECT_NE(r.outcome, TrialOutcome::Infeasible) << "the open gripper does not touch the box";
  EXPECT_FALSE(r.detail.empty());
}

TEST(PhysicsTrial, SphereGraspedThroughItsCentreSucceedsButOnAChordNearItsTopFails) {
  const PhysicsTrial trial(sphere_object(0.03, 400), parallel_gripper(), PhysicsParams{});
  TrialWorkspace ws;
  // Pads centred on the sphere's equator: the contact normals are the closing axis.
  const TrialResult centre = trial.run(top_down_pose({0, 0, 0.04}), ws);
  EXPECT_EQ(centre.outcome, TrialOutcome::Success) << describe(centre);
  // Pads centred 2.5 cm above the centre of the 3 cm sphere: the contact normals are 56 degrees
  // off the closing axis, far outside the friction cone (27 degrees for mu = 0.5).
  const TrialResult chord = trial.run(top_down_pose({0, 0, 0.04 + 0.025}), ws);
  EXPECT_FALSE(chord.success()) << describe(chord);
  EXPECT_NE(chord.outcome, TrialOutcome::Infeasible);
}

TEST(PhysicsTrial, ObjectWiderThanTheApertureIsInfeasible) {
  const PhysicsTrial trial(box_object({0.10, 0.06, 0.06}), parallel_gripper(0.085), PhysicsParams{});
  TrialWorkspace ws;
  TrialRecord record;
  const TrialResult r = trial.run(top_down_pose(kSquareWrist), ws, &record);
  EXPECT_EQ(r.outcome, TrialOutcome::Infeasible) << describe(r);
  EXPECT_NE(r.detail.find("penetrates the object"), std::string::npos) << r.detail;
  EXPECT_NE(r.detail.find("pad"), std::string::npos) << r.detail;
  EXPECT_EQ(r.sim_time, 0.0);
  EXPECT_EQ(r.slip, 0.0);
  EXPECT_TRUE(record.time.empty());
  // The workspace is still usable afterwards.
  const PhysicsTrial narrow(box_object(kBox), parallel_gripper(0.085), short_protocol());
  EXPECT_EQ(narrow.run(top_down_pose(kSquareWrist), ws).outcome, TrialOutcome::Success);
}

TEST(PhysicsTrial, PenetrationWithinTheToleranceIsNotInfeasible) {
  // The pads' open faces 0.5 mm inside the box: below the 1 mm tolerance; 3 mm inside: above.
  const PhysicsTrial trial(box_object({0.085 + 0.001, 0.06, 0.06}), parallel_gripper(0.085),
                           short_protocol());
  TrialWorkspace ws;
  EXPECT_NE(trial.run(top_down_pose(kSquareWrist), ws).outcome, TrialOutcome::Infeasible);
  const PhysicsTrial deeper(box_object({0.085 + 0.006, 0.06, 0.06}), parallel_gripper(0.085),
                            short_protocol());
  EXPECT_EQ(deeper.run(top_down_pose(kSquareWrist), ws).outcome, TrialOutcome::Infeasible);
}

TEST(PhysicsTrial, NothingBetweenTheFingersIsNoGrasp) {
  const PhysicsTrial trial(box_object(kBox), parallel_gripper(), PhysicsParams{});
  TrialWorkspace ws;
  const TrialResult r = trial.run(top_down_pose({0.3, 0, 0}), ws);  // 30 cm to the side
  EXPECT_EQ(r.outcome, TrialOutcome::NoGrasp) << describe(r);
  EXPECT_EQ(r.pads_in_contact, 0);
  EXPECT_NE(r.detail.find("0 of 2 pads"), std::string::npos) << r.detail;
  EXPECT_LE(r.sim_time, PhysicsParams{}.close_time_max);
}

TEST(PhysicsTrial, IndependentFingersAndThreeFingerRadialHandGraspToo) {
  // Independent parallel jaws on the box.
  const PhysicsTrial independent(box_object(kBox), parallel_gripper(0.085, Closing::Independent),
                                 short_protocol());
  TrialWorkspace ws;
  EXPECT_EQ(independent.run(top_down_pose(kSquareWrist), ws).outcome, TrialOutcome::Success);
  // The radial three-finger hand (pads 4.4 cm tall, 5.3 cm in front of the palm) around a 6.6 cm
  // cylinder, top down with the palm face 1 cm above it: all three pads hold it.
  ObjectGeometry cylinder;
  cylinder.hulls.push_back(test::cylinder_cloud(0.033, 0.1, 0.005).points);
  cylinder.source = "test cylinder";
  const PhysicsTrial radial(cylinder, load_gripper(test::shipped_gripper("radial-3f")), short_protocol());
  const TrialResult r = radial.run(top_down_pose({0, 0, 0.06}), ws);
  EXPECT_EQ(r.outcome, TrialOutcome::Success) << describe(r);
  EXPECT_EQ(r.pads_in_contact, 3);
}

// ---------------------------------------------------------------------------------------------
// Determinism, workspaces and records

void expect_same(const TrialResult& a, const TrialResult& b) {
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.slip, b.slip);  // bit-identical, not approximately equal
  EXPECT_EQ(a.pads_in_contact, b.pads_in_contact);
  EXPECT_EQ(a.sim_time, b.sim_time);
  EXPECT_EQ(a.detail, b.detail);
}

void expect_same(const TrialRecord& a, const TrialRecord& b) {
  ASSERT_EQ(a.time.size(), b.time.size());
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.phase, b.phase);
  for (std::size_t i = 0; i < a.time.size(); ++i) {
    EXPECT_TRUE(a.object[i].matrix() == b.object[i].matrix()) << "sample " << i;
    EXPECT_TRUE(a.wrist[i].matrix() == b.wrist[i].matrix()) << "sample " << i;
    ASSERT_EQ(a.pads[i].size(), b.pads[i].size());
    for (std::size_t k = 0; k < a.pads[i].size(); ++k) EXPECT_TRUE(a.pads[i][k] == b.pads[i][k]);
  }
}

TEST(PhysicsTrial, SameInputsGiveIdenticalResultsAndRecordsInAnyWorkspaceAndThread) {
  const PhysicsTrial trial(box_object(kBox), parallel_gripper(), short_protocol());
  const Eigen::Isometry3d pose = top_down_pose(kSquareWrist);
  const Eigen::Isometry3d tilted = pose * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY());
  TrialWorkspace ws;
  TrialRecord rec1, rec2, rec3;
  const TrialResult r1 = trial.run(pose, ws, &rec1);
  trial.run(tilted, ws);  // something else in between
  const TrialResult r2 = trial.run(pose, ws, &rec2);
  ASSERT_EQ(r1.outcome, TrialOutcome::Success) << describe(r1);
  expect_same(r1, r2);
  expect_same(rec1, rec2);
  // Concurrently, each thread with its own workspace.
  TrialResult r3, r4;
  std::thread a([&] {
    TrialWorkspace w;
    r3 = trial.run(pose, w, &rec3);
  });
  std::thread b([&] {
    TrialWorkspace w;
    r4 = trial.run(tilted, w);
  });
  a.join();
  b.join();
  expect_same(r1, r3);
  expect_same(rec1, rec3);
  TrialWorkspace w;
  expect_same(trial.run(tilted, w), r4);
}

TEST(PhysicsTrial, AWorkspaceMovesBetweenTrialsOfDifferentModels) {
  const PhysicsTrial box(box_object(kBox), parallel_gripper(), short_protocol());
  const Eigen::Isometry3d pose = top_down_pose(kSquareWrist);
  TrialWorkspace fresh_box, fresh_sphere, shared;
  const TrialResult expected_box = box.run(pose, fresh_box);
  TrialResult expected_sphere;
  {
    const PhysicsTrial sphere(sphere_object(0.03, 200), parallel_gripper(), short_protocol());
    expected_sphere = sphere.run(top_down_pose({0, 0, 0.04}), fresh_sphere);
    expect_same(sphere.run(top_down_pose({0, 0, 0.04}), shared), expected_sphere);
  }  // the sphere trial is gone; `shared` keeps what it needs
  expect_same(box.run(pose, shared), expected_box);
  TrialWorkspace moved = std::move(shared);
  expect_same(box.run(pose, moved), expected_box);
}

TEST(PhysicsTrial, RecordSamplesEveryStrideStepsThroughThePhasesInOrder) {
  const PhysicsParams params = short_protocol();
  const PhysicsTrial trial(box_object(kBox), parallel_gripper(), params);
  TrialWorkspace ws;
  TrialRecord rec;
  rec.stride = 7;
  const Eigen::Isometry3d pose = top_down_pose(kSquareWrist);
  const TrialResult r = trial.run(pose, ws, &rec);
  ASSERT_EQ(r.outcome, TrialOutcome::Success) << describe(r);
  EXPECT_EQ(rec.stride, 7);
  ASSERT_FALSE(rec.time.empty());
  const std::size_t n = rec.time.size();
  EXPECT_EQ(rec.phase.size(), n);
  EXPECT_EQ(rec.object.size(), n);
  EXPECT_EQ(rec.wrist.size(), n);
  EXPECT_EQ(rec.pads.size(), n);
  EXPECT_NEAR(double(n), r.sim_time / (7 * params.timestep), 1.5);
  for (std::size_t i = 1; i < n; ++i) EXPECT_NEAR(rec.time[i] - rec.time[i - 1], 7 * params.timestep, 1e-9);
  // Phases in protocol order, each present.
  const std::vector<std::string> order = {"close", "lift", "hold", "shake"};
  std::size_t at = 0;
  for (const std::string& ph : rec.phase) {
    while (at < order.size() && order[at] != ph) ++at;
    ASSERT_LT(at, order.size()) << "phase '" << ph << "' out of order";
  }
  for (const std::string& ph : order)
    EXPECT_NE(std::find(rec.phase.begin(), rec.phase.end(), ph), rec.phase.end());
  // First sample: everything where it was placed; pads at their open contact-face centres.
  EXPECT_EQ(rec.time[0], 0.0);
  EXPECT_TRUE(rec.object[0].isApprox(Eigen::Isometry3d::Identity(), 1e-12));
  EXPECT_TRUE(rec.wrist[0].isApprox(pose, 1e-12));
  const GripperModel g = parallel_gripper();
  for (std::size_t k = 0; k < 2; ++k)
    EXPECT_LT((rec.pads[0][k] - pose * g.fingers[k].pad_center).norm(), 1e-12);
  // Lifted by lift_height along +z at the hold; the pads closed on the 4 cm box faces.
  for (std::size_t i = 0; i < n; ++i)
    if (rec.phase[i] == "hold") {
      EXPECT_NEAR(rec.wrist[i].translation().z(), pose.translation().z() + params.lift_height, 1e-6);
      EXPECT_NEAR(rec.object[i].translation().z(), params.lift_height, 0.005);
      EXPECT_NEAR((rec.pads[i][0] - rec.pads[i][1]).norm(), kBox.x(), 0.002);
    }
  // A stride below 1 is an error.
  TrialRecord bad;
  bad.stride = 0;
  EXPECT_GRASPMAP_ERROR(trial.run(pose, ws, &bad), "stride");
}

// ---------------------------------------------------------------------------------------------
// The model

TEST(PhysicsTrial, MjcfHasAutolimitsAndIsCompiledFromMemory) {
  const test::TempDir dir;
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir.path());
  const PhysicsTrial trial(box_object(kBox), parallel_gripper(), PhysicsParams{});
  std::filesystem::current_path(cwd);
  EXPECT_TRUE(dir.entries().empty()) << "nothing may be written to the working directory";
  const std::string& x = trial.mjcf();
  EXPECT_EQ(x.rfind("<mujoco", 0), 0u);
  EXPECT_NE(x.find("<compiler autolimits=\"true\""), std::string::npos);
  EXPECT_NE(x.find("<freejoint name=\"object\"/>"), std::string::npos);
  EXPECT_NE(x.find("<mesh name=\"hull_0\" vertex=\""), std::string::npos);  // inline vertices, no files
  EXPECT_EQ(x.find("file="), std::string::npos);
  EXPECT_NE(x.find("gravity=\"0 0 0\""), std::string::npos);  // weight applied as a body force
  EXPECT_NE(x.find("cone=\"elliptic\""), std::string::npos);
  EXPECT_NE(x.find("name=\"pad_1\""), std::string::npos);
  EXPECT_NE(x.find("name=\"pad_2\""), std::string::npos);
  EXPECT_NE(x.find("<joint joint1=\"finger_2\" joint2=\"finger_1\""), std::string::npos)
      << "symmetric jaws are coupled";
  EXPECT_NE(x.find("ctrlrange=\"0 20\""), std::string::npos) << "force limit = finger_force";
  const PhysicsTrial independent(box_object(kBox), parallel_gripper(0.085, Closing::Independent),
                                 PhysicsParams{});
  EXPECT_EQ(independent.mjcf().find("<equality>"), std::string::npos);
  // The same inputs give the same text.
  EXPECT_EQ(PhysicsTrial(box_object(kBox), parallel_gripper(), PhysicsParams{}).mjcf(), x);
}

TEST(PhysicsTrial, MujocoCompileErrorsAndBadInputsThrowOneLineErrors) {
  PhysicsParams tiny_mass;
  tiny_mass.object_mass = 1e-16;  // passes the > 0 check; MuJoCo rejects the inertia
  EXPECT_GRASPMAP_ERROR(PhysicsTrial(box_object(kBox), parallel_gripper(), tiny_mass), "'test box'",
                        "MuJoCo cannot compile the model", "inertia");
  PhysicsParams bad;
  bad.friction = -1;
  EXPECT_GRASPMAP_ERROR(PhysicsTrial(box_object(kBox), parallel_gripper(), bad),
                        "PhysicsParams::friction:", "-1");
  bad = PhysicsParams{};
  bad.timestep = std::nan("");
  EXPECT_GRASPMAP_ERROR(PhysicsTrial(box_object(kBox), parallel_gripper(), bad), "PhysicsParams::timestep:");
  bad = PhysicsParams{};
  bad.min_pads = 0;
  EXPECT_GRASPMAP_ERROR(PhysicsTrial(box_object(kBox), parallel_gripper(), bad), "PhysicsParams::min_pads:");
  bad.min_pads = 3;
  EXPECT_GRASPMAP_ERROR(PhysicsTrial(box_object(kBox), parallel_gripper(), bad),
                        "PhysicsParams::min_pads:", "2 fingers");
  ObjectGeometry empty;
  empty.source = "nothing";
  EXPECT_GRASPMAP_ERROR(PhysicsTrial(empty, parallel_gripper(), PhysicsParams{}), "'nothing'", "no hulls");
  ObjectGeometry flat;
  flat.source = "flat";
  flat.hulls.push_back({{0, 0, 0}, {0.01, 0, 0}, {0, 0.01, 0}, {0.01, 0.01, 0}});
  EXPECT_GRASPMAP_ERROR(PhysicsTrial(flat, parallel_gripper(), PhysicsParams{}), "'flat'", "hull 0", "flat");
  ObjectGeometry spheres;
  spheres.sphere_centers = {{0, 0, 0}};
  EXPECT_GRASPMAP_ERROR(PhysicsTrial(spheres, parallel_gripper(), PhysicsParams{}), "sphere_radius");
}

// ---------------------------------------------------------------------------------------------
// Object geometry

TEST(PhysicsGeometry, LoadCollisionHullsNamesTheBadFolderOrFile) {
  const test::TempDir dir;
  const Eigen::Isometry3d id = Eigen::Isometry3d::Identity();
  EXPECT_GRASPMAP_ERROR(load_collision_hulls(dir.file("missing"), id), "missing", "no such folder");
  const std::string file = dir.write("plain.txt", "x");
  EXPECT_GRASPMAP_ERROR(load_collision_hulls(file, id), "plain.txt", "not a folder");
  const std::string folder = dir.path().string();
  EXPECT_GRASPMAP_ERROR(load_collision_hulls(folder, id), folder.c_str(), "no *.obj or *.stl");
  dir.write("a_good.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n");
  dir.write("b_bad.obj", "v 0 0 0\nv 1 0 zero\nf 1 2 3\n");
  EXPECT_GRASPMAP_ERROR(load_collision_hulls(folder, id), "b_bad.obj", "line 2");
  std::filesystem::remove(dir.file("b_bad.obj"));
  dir.write("c_flat.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n");
  EXPECT_GRASPMAP_ERROR(load_collision_hulls(folder, id), "c_flat.obj", "flat or degenerate");
}

TEST(PhysicsGeometry, LoadCollisionHullsMovesVerticesIntoTheObjectFrameInNameOrder) {
  const test::TempDir dir;
  dir.write("piece_b.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n");
  dir.write("piece_a.OBJ",
            "v 5 5 5\nv 6 5 5\nv 5 6 5\nv 5 5 6\nv 5.1 5.1 5.1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n");
  dir.write("notes.md", "not a mesh");
  Eigen::Isometry3d object_from_input = Eigen::Isometry3d::Identity();
  object_from_input.translation() = Eigen::Vector3d(0, 0, -1);
  object_from_input.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const ObjectGeometry g = load_collision_hulls(dir.path().string(), object_from_input);
  EXPECT_EQ(g.source, dir.path().string());
  ASSERT_EQ(g.hulls.size(), 2u);
  ASSERT_EQ(g.hulls[0].size(), 4u) << "piece_a first; its interior vertex is dropped";
  ASSERT_EQ(g.hulls[1].size(), 4u);
  const auto contains = [](const std::vector<Eigen::Vector3d>& vs, const Eigen::Vector3d& p) {
    return std::any_of(vs.begin(), vs.end(),
                       [&](const Eigen::Vector3d& v) { return (v - p).norm() < 1e-12; });
  };
  EXPECT_TRUE(contains(g.hulls[0], object_from_input * Eigen::Vector3d(6, 5, 5)));
  EXPECT_TRUE(contains(g.hulls[0], Eigen::Vector3d(-5, 6, 4)));
  EXPECT_TRUE(contains(g.hulls[1], Eigen::Vector3d(0, 1, -1)));
  EXPECT_TRUE(g.sphere_centers.empty());
}

TEST(PhysicsGeometry, SpheresFromPointsThinToTheRadiusAndCoverEveryPoint) {
  const Cloud cloud = test::box_cloud({0.04, 0.05, 0.06}, 0.002);
  const double r = 0.006;
  const ObjectGeometry g = spheres_from_points(cloud.points, r);
  EXPECT_EQ(g.sphere_radius, r);
  EXPECT_TRUE(g.hulls.empty());
  ASSERT_GT(g.sphere_centers.size(), 50u);
  EXPECT_LT(g.sphere_centers.size(), cloud.points.size() / 4);
  for (std::size_t i = 0; i < g.sphere_centers.size(); ++i)
    for (std::size_t j = i + 1; j < g.sphere_centers.size(); ++j)
      ASSERT_GE((g.sphere_centers[i] - g.sphere_centers[j]).norm(), r) << i << " " << j;
  for (const auto& p : cloud.points) {
    double nearest = 1;
    for (const auto& c : g.sphere_centers) nearest = std::min(nearest, (c - p).norm());
    ASSERT_LT(nearest, r);
  }
  // With normals: the same centres, each moved r inward.
  const ObjectGeometry inset = spheres_from_points(cloud.points, cloud.normals, r);
  ASSERT_EQ(inset.sphere_centers.size(), g.sphere_centers.size());
  for (std::size_t i = 0; i < g.sphere_centers.size(); ++i)
    EXPECT_NEAR((inset.sphere_centers[i] - g.sphere_centers[i]).norm(), r, 1e-12);
  EXPECT_GRASPMAP_ERROR(spheres_from_points(cloud.points, 0.0), "spheres_from_points::radius:", "> 0");
  EXPECT_GRASPMAP_ERROR(spheres_from_points({}, 0.01), "no points");
  EXPECT_GRASPMAP_ERROR(spheres_from_points(cloud.points, {}, 0.01), "normals for");
}

TEST(PhysicsTrial, SphereSetObjectIsGrasped) {
  // The 4 x 6 x 6 cm box as 6 mm spheres touching its faces from inside.
  const Cloud cloud = test::box_cloud(kBox, 0.003);
  const ObjectGeometry spheres = spheres_from_points(cloud.points, cloud.normals, 0.006);
  const PhysicsTrial trial(spheres, parallel_gripper(), PhysicsParams{});
  TrialWorkspace ws;
  const TrialResult r = trial.run(top_down_pose(kSquareWrist), ws);
  EXPECT_EQ(r.outcome, TrialOutcome::Success) << describe(r);
  // The same box 2 mm wider than the aperture on each side is infeasible with spheres too.
  const Cloud wide = test::box_cloud({0.085 + 0.004, 0.06, 0.06}, 0.003);
  const PhysicsTrial wide_trial(spheres_from_points(wide.points, wide.normals, 0.006), parallel_gripper(),
                                short_protocol());
  EXPECT_EQ(wide_trial.run(top_down_pose(kSquareWrist), ws).outcome, TrialOutcome::Infeasible);
}

TEST(PhysicsTrial, OutcomeNames) {
  EXPECT_STREQ(to_string(TrialOutcome::Success), "success");
  EXPECT_STREQ(to_string(TrialOutcome::Infeasible), "infeasible");
  EXPECT_STREQ(to_string(TrialOutcome::NoGrasp), "no_grasp");
  EXPECT_STREQ(to_string(TrialOutcome::DroppedLift), "dropped_lift");
  EXPECT_STREQ(to_string(TrialOutcome::DroppedHold), "dropped_hold");
  EXPECT_STREQ(to_string(TrialOutcome::DroppedShake), "dropped_shake");
  EXPECT_STREQ(to_string(TrialOutcome::Slipped), "slipped");
}

// ---------------------------------------------------------------------------------------------
// Inertia helpers (src/geometry/convex_solid.hpp)

TEST(PhysicsInertia, BoxHullHasTheExactVolumeCentroidAndInertia) {
  const Eigen::Vector3d size(0.02, 0.04, 0.1), center(0.3, -0.2, 0.1);
  std::vector<Eigen::Vector3d> pts = box_corners(size, center);
  pts.push_back(center);  // interior points do not change the solid
  pts.push_back(center + Eigen::Vector3d(0.005, 0.01, -0.02));
  ConvexSolid solid;
  ASSERT_TRUE(convex_solid(pts, solid));
  EXPECT_EQ(solid.vertices.size(), 8u);
  EXPECT_NEAR(solid.volume, size.prod(), 1e-15);
  EXPECT_LT((solid.centroid - center).norm(), 1e-12);
  const MassProperties mp = uniform_mass({solid}, 2.0);
  EXPECT_EQ(mp.mass, 2.0);
  EXPECT_LT((mp.com - center).norm(), 1e-12);
  const Eigen::Vector3d s2 = size.cwiseProduct(size);
  const Eigen::Vector3d expected(2.0 / 12 * (s2.y() + s2.z()), 2.0 / 12 * (s2.x() + s2.z()),
                                 2.0 / 12 * (s2.x() + s2.y()));
  EXPECT_LT((mp.inertia.diagonal() - expected).norm(), 1e-12);
  EXPECT_LT((mp.inertia - Eigen::Matrix3d(expected.asDiagonal())).norm(), 1e-12) << mp.inertia;
}

TEST(PhysicsInertia, TwoPiecesShareTheMassByVolumeAndRotatedBoxesRotateTheTensor) {
  ConvexSolid a, b;
  ASSERT_TRUE(convex_solid(box_corners({0.01, 0.01, 0.01}, {-0.1, 0, 0}), a));
  ASSERT_TRUE(convex_solid(box_corners({0.02, 0.01, 0.01}, {0.1, 0, 0}), b));  // twice the volume
  const MassProperties mp = uniform_mass({a, b}, 3.0);
  EXPECT_NEAR(mp.com.x(), (1 * -0.1 + 2 * 0.1) / 3, 1e-12);
  // About y: each piece's own inertia plus its mass times its squared distance to the com.
  const double iy = 1.0 / 12 * (0.01 * 0.01 + 0.01 * 0.01) + 1.0 * std::pow(-0.1 - mp.com.x(), 2) +
                    2.0 / 12 * (0.02 * 0.02 + 0.01 * 0.01) + 2.0 * std::pow(0.1 - mp.com.x(), 2);
  EXPECT_NEAR(mp.inertia(1, 1), iy, 1e-12);
  // A rotated box: I' = R I R^T.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<Eigen::Vector3d> corners = box_corners({0.02, 0.04, 0.1});
  for (auto& c : corners) c = R * c;
  ConvexSolid rotated;
  ASSERT_TRUE(convex_solid(corners, rotated));
  const MassProperties rp = uniform_mass({rotated}, 1.0);
  const Eigen::Matrix3d body =
      Eigen::Vector3d(1.0 / 12 * (0.0016 + 0.01), 1.0 / 12 * (0.0004 + 0.01), 1.0 / 12 * (0.0004 + 0.0016))
          .asDiagonal();
  EXPECT_LT((rp.inertia - R * body * R.transpose()).norm(), 1e-12) << rp.inertia;
}

TEST(PhysicsInertia, SimplifiedHullStaysWithinTheTolerance) {
  // A finely sampled sphere: the simplified hull keeps far fewer vertices, all of them input
  // points, and loses little volume.
  const std::vector<Eigen::Vector3d> pts = test::sphere_cloud(0.05, 3000).points;
  ConvexSolid exact, simple;
  ASSERT_TRUE(convex_solid(pts, exact));
  ASSERT_TRUE(convex_solid(pts, simple, 0.0005));
  EXPECT_EQ(exact.vertices.size(), 3000u);
  EXPECT_LT(simple.vertices.size(), 600u);
  EXPECT_LT(simple.volume, exact.volume);
  // Points within 0.5 mm (plus Qhull's merging) of the simplified hull: the volume lost is at
  // most that shell.
  EXPECT_GT(simple.volume, exact.volume - 4 * M_PI * 0.05 * 0.05 * 0.0006);
  EXPECT_FALSE(convex_solid({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, simple));
}

// ---------------------------------------------------------------------------------------------
// Real data

TEST(PhysicsTrial, SoupCanHullsGiveARunningTrial) {
  const auto dir = test::shared_data() / "objects/005_tomato_soup_can/collision_hulls";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "shared data absent: " << dir;
  // The scan stands on z = 0 with x = y = 0 at its centre; its object frame is at the centroid
  // (mid-height of the 10.1 cm can, close enough for a grasp at the middle).
  Eigen::Isometry3d object_from_input = Eigen::Isometry3d::Identity();
  object_from_input.translation() = Eigen::Vector3d(0, 0, -0.0505);
  const ObjectGeometry can = load_collision_hulls(dir.string(), object_from_input);
  ASSERT_EQ(can.hulls.size(), 1u);
  EXPECT_GT(can.hulls[0].size(), 1000u);
  const GripperModel robotiq = load_gripper(test::shipped_gripper("robotiq-2f85"));
  const PhysicsTrial trial(can, robotiq, PhysicsParams{});
  // Side grasp: approach along object +y, closing along x across the 6.7 cm diameter, pad
  // centres (4.07 cm in front of the palm face) at the can's axis.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // wrist x = x, y = -z, z = +y
  pose.translation() = Eigen::Vector3d(0, -0.0407, 0);
  TrialWorkspace ws;
  const TrialResult r = trial.run(pose, ws);
  EXPECT_EQ(r.outcome, TrialOutcome::Success) << describe(r);
  EXPECT_EQ(r.pads_in_contact, 2);
  // From above, the palm would sit inside the can: infeasible.
  EXPECT_EQ(trial.run(top_down_pose({0, 0, 0.02}), ws).outcome, TrialOutcome::Infeasible);
}

// ---------------------------------------------------------------------------------------------
// Placement test: exact penetration depth (src/physics/physics_overlap.hpp)

physics::ConvexPolytope box_polytope(const Eigen::Vector3d& size) {
  ConvexSolid solid;
  EXPECT_TRUE(convex_solid(box_corners(size), solid));
  return physics::make_polytope(solid);
}

TEST(PhysicsOverlap, SeparatingAxisDepthIsExactForBoxesFacesEdgesAndSpheres) {
  const physics::ConvexPolytope cube = box_polytope({0.1, 0.1, 0.1});  // faces at +-0.05
  EXPECT_EQ(cube.face_normals.size(), 3u);  // distinct up to sign (each face is two triangles)
  physics::OrientedBox b;
  b.half = {0.01, 0.01, 0.01};
  b.center = {0.058, 0, 0};  // 2 mm into the +x face
  EXPECT_NEAR(physics::penetration_depth(b, cube), 0.002, 1e-12);
  b.center = {0.063, 0.02, -0.01};  // 3 mm clear of it
  EXPECT_NEAR(physics::penetration_depth(b, cube), -0.003, 1e-12);
  // Rotated 45 degrees about z: its edge reaches 0.01 sqrt(2) from its centre along x.
  b.axes = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  b.center = {0.05 + 0.01 * std::sqrt(2.0) - 0.0015, 0, 0};
  EXPECT_NEAR(physics::penetration_depth(b, cube), 0.0015, 1e-12);
  // Near the cube's (+x, +y) edge, rotated 45 degrees: separated only along the box's own face
  // normal (1, 1, 0) / sqrt(2); every cube face normal sees the two overlapping.
  b.axes = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  b.center = Eigen::Vector3d(0.05, 0.05, 0) + (0.01 + 0.001) * Eigen::Vector3d(1, 1, 0).normalized();
  EXPECT_NEAR(physics::penetration_depth(b, cube), -0.001, 1e-12);
  // Spheres: radius minus the signed distance to the box.
  b.axes.setIdentity();
  b.center.setZero();
  EXPECT_NEAR(physics::penetration_depth(b, Eigen::Vector3d(0.014, 0, 0), 0.005), 0.001, 1e-12);
  EXPECT_NEAR(physics::penetration_depth(b, Eigen::Vector3d(0.013, 0.014, 0), 0.004), 0.004 - 0.005, 1e-12);
  EXPECT_NEAR(physics::penetration_depth(b, Eigen::Vector3d(0.005, 0, 0), 0.001), 0.006, 1e-12);
}

// Regression (cracker box + Franka hand): the map called the tilted grasp of a flat box side
// collision-free, MuJoCo's MPR depth (measured along the centre-to-centre direction, with the
// 1 mm contact margin) called the open fingers 4-5 mm deep, so every top cell was "infeasible".
// A grasp with 1.5 mm of true clearance must be feasible; 2.5 mm of true overlap must not.
TEST(PhysicsTrial, TiltedGraspOfAFlatSideWithClearanceIsFeasibleAndOverlapIsNot) {
  const double aperture = 0.085, theta = M_PI / 6, pad = 0.02;
  const GripperModel gripper = parallel_gripper(aperture);
  // Wrist: approach -y onto the +y face (palm face 3 mm above it), closing tilted by theta in
  // the x-z plane. The pads' inner corners come nearest the x faces, at |x| = a cos - w/2 sin.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d x(std::cos(theta), 0, std::sin(theta)), z(0, -1, 0);
  pose.linear() << x, z.cross(x), z;
  const double depth_y = 0.164, nearest = aperture / 2 * std::cos(theta) - pad / 2 * std::sin(theta);
  pose.translation() = Eigen::Vector3d(0, depth_y / 2 + 0.003, 0.06);
  TrialWorkspace ws;
  for (const double gap : {0.0015, -0.0025}) {
    const Eigen::Vector3d size(2 * (nearest - gap), depth_y, 0.2134);
    const PhysicsTrial trial(box_object(size), gripper, short_protocol());
    const TrialResult r = trial.run(pose, ws);
    if (gap > 0) {
      EXPECT_NE(r.outcome, TrialOutcome::Infeasible) << "clearance " << gap << ": " << describe(r);
    } else {
      EXPECT_EQ(r.outcome, TrialOutcome::Infeasible) << "overlap " << -gap << ": " << describe(r);
      EXPECT_NE(r.detail.find("by 2.5 mm"), std::string::npos) << r.detail;
    }
  }
}

}  // namespace
}  // namespace graspmap

namespace graspmap {
namespace {

// The field table describes every field once: defaults pass, and each field outside its range
// is refused with its own name.
TEST(PhysicsParamsTable, EveryFieldIsCheckedUnderItsName) {
  const PhysicsParams defaults;
  EXPECT_NO_THROW(check(defaults));
  std::set<std::string> names;
  for (const ParamField<PhysicsParams>& f : physics_param_fields()) {
    EXPECT_TRUE(names.insert(f.name).second) << f.name << " listed twice";
    EXPECT_TRUE(f.accepts(f.get(defaults))) << f.name;
    PhysicsParams bad = defaults;
    std::visit([&](auto member) { bad.*member = -1; }, f.member);
    EXPECT_EQ(
        test::error_message([&] { check(bad); }).rfind(std::string("PhysicsParams::") + f.name + ":", 0), 0u)
        << f.name;
    if (std::holds_alternative<double PhysicsParams::*>(f.member)) {
      PhysicsParams nan = defaults;
      nan.*std::get<double PhysicsParams::*>(f.member) = std::nan("");
      EXPECT_THROW(check(nan), Error) << f.name;
    }
  }
  // The struct's 26 doubles and 2 ints (shake_cycles, min_pads), each listed.
  EXPECT_EQ(names.size(), 28u);
}

}  // namespace
}  // namespace graspmap
