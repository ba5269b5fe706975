// Wrench-space measures (src/grasp/wrench.cpp) against hand-worked and independently computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "graspmap/wrench.hpp"

using namespace graspmap;

namespace {

Contact contact(Eigen::Vector3d p, Eigen::Vector3d n) {
  Contact c;
  c.position = p;
  c.normal = n.normalized();
  return c;
}

std::vector<Contact> three_at_120() {
  std::vector<Contact> cs;
  for (int i = 0; i < 3; ++i) {
    const double a = 2 * M_PI * i / 3;
    const Eigen::Vector3d p(std::cos(a), std::sin(a), 0);
    cs.push_back(contact(p, -p));
  }
  return cs;
}

// Two opposite faces x = -+0.03 of a box, 4 contacts each at (+-0.01, +-0.01).
std::vector<Contact> opposed_box_patches() {
  std::vector<Contact> cs;
  for (int s : {-1, 1})
    for (int i = 0; i < 4; ++i)
      cs.push_back(contact({0.03 * s, i & 1 ? 0.01 : -0.01, i & 2 ? 0.01 : -0.01}, {-double(s), 0, 0}));
  return cs;
}

}  // namespace

TEST(WrenchPrimitives, FollowTheDocumentedConventions) {
  WrenchParams p;
  p.friction = 0.5;
  p.cone_edges = 4;
  p.torque_scale = 2.0;
  std::vector<Eigen::Matrix<double, 6, 1>> w;
  append_primitive_wrenches(contact({1, 0, 0}, {0, 0, 1}), p, w);
  ASSERT_EQ(w.size(), 4u);
  // n = z, a = x: t = z x x = y, b = z x y = -x. f_0 = n + mu t = (0, .5, 1);
  // torque (1,0,0) x (0,.5,1) / 2 = (0, -1, .5) / 2.
  Eigen::Matrix<double, 6, 1> w0;
  w0 << 0, 0.5, 1, 0, -0.5, 0.25;
  EXPECT_LT((w[0] - w0).norm(), 1e-15);
  // f_1 = n + mu b = (-.5, 0, 1); torque (1,0,0) x (-.5,0,1) / 2 = (0,-1,0) / 2.
  Eigen::Matrix<double, 6, 1> w1;
  w1 << -0.5, 0, 1, 0, -0.5, 0;
  EXPECT_LT((w[1] - w1).norm(), 1e-15);
  // |n_x| >= 0.9 switches a to y: t = x x y = z.
  w.clear();
  p.cone_edges = 1;
  append_primitive_wrenches(contact({0, 0, 0}, {1, 0, 0}), p, w);
  EXPECT_LT((w[0].head<3>() - Eigen::Vector3d(1, 0, 0.5)).norm(), 1e-15);
}

TEST(WrenchMeasures, ThreeContactsAt120DegreesMatchTheIndependentReference) {
  WrenchParams p;  // mu 0.5, m 8, c = 0, rho = 1
  const WrenchMeasures m = wrench_measures(three_at_120(), p);
  EXPECT_TRUE(m.force_closure);
  // tests/python/wrench_reference.py (numpy + scipy ConvexHull) gives these values.
  EXPECT_NEAR(m.epsilon_l1, 0.275925155686099, 1e-9);
  EXPECT_NEAR(m.epsilon_linf, 0.6708203932499367, 1e-9);
  EXPECT_NEAR(m.gws_volume_l1, 0.07887983515728351, 1e-9);
  // G G^T = diag(3,3,3,1.5,1.5,3) by hand: sigma_min = sqrt(1.5), isotropy = sqrt(1/2).
  EXPECT_NEAR(m.min_singular_value, std::sqrt(1.5), 1e-12);
  EXPECT_NEAR(m.isotropy, std::sqrt(0.5), 1e-12);
  // epsilon_l1 <= epsilon_linf: the L1 hull lies inside the Linf hull.
  EXPECT_LE(m.epsilon_l1, m.epsilon_linf);
  // The L1 support along a pure torque about z is mu * max|sin| = 0.5 >= epsilon.
  EXPECT_LT(m.epsilon_l1, 0.5);
}

TEST(WrenchMeasures, MoreFrictionNeverLowersEpsilon) {
  WrenchParams p;
  p.compute_linf = false;
  double last = 0;
  for (double mu : {0.2, 0.4, 0.6, 0.8}) {
    p.friction = mu;
    const WrenchMeasures m = wrench_measures(three_at_120(), p);
    ASSERT_TRUE(m.force_closure) << mu;
    EXPECT_GT(m.epsilon_l1, last) << mu;
    last = m.epsilon_l1;
  }
}

TEST(WrenchMeasures, OpposedPatchesOnABoxAreForceClosure) {
  WrenchParams p;
  p.torque_scale = 0.05;
  p.compute_linf = false;
  const WrenchMeasures m = wrench_measures(opposed_box_patches(), p);
  EXPECT_TRUE(m.force_closure);
  EXPECT_NEAR(m.epsilon_l1, 0.1414213562373095, 1e-9);  // wrench_reference.py
  EXPECT_NEAR(m.gws_volume_l1, 0.09078444757831383, 1e-9);
  EXPECT_NEAR(m.min_singular_value, 0.8, 1e-12);
  EXPECT_EQ(m.epsilon_linf, 0.0);  // not asked for
}

TEST(WrenchMeasures, GroupedLinfTreatsEachFingerAsOneUnitOfForce) {
  // Per finger: Linf hull of finger sums >= the L1 epsilon; and each contact its own finger
  // gives a larger hull still (more force budget).
  std::vector<Contact> cs = three_at_120();
  WrenchParams p;
  const WrenchMeasures single = wrench_measures(cs, {0, 1, 2}, p);
  const WrenchMeasures plain = wrench_measures(cs, p);
  EXPECT_NEAR(single.epsilon_linf, plain.epsilon_linf, 1e-12);
  const WrenchMeasures one_finger = wrench_measures(cs, {0, 0, 0}, p);
  EXPECT_NEAR(one_finger.epsilon_linf, one_finger.epsilon_l1, 1e-12);  // one finger: Linf = L1 u {0}
}

TEST(WrenchMeasures, TwoOpposedPointContactsCannotResistTorqueAboutTheirAxis) {
  WrenchParams p;
  p.friction = 1.0;
  const WrenchMeasures m =
      wrench_measures({contact({1, 0, 0}, {-1, 0, 0}), contact({-1, 0, 0}, {1, 0, 0})}, p);
  EXPECT_FALSE(m.force_closure);
  EXPECT_EQ(m.epsilon_l1, 0.0);
  EXPECT_EQ(m.epsilon_linf, 0.0);
  EXPECT_EQ(m.gws_volume_l1, 0.0);
  EXPECT_EQ(m.min_singular_value, 0.0);  // [I I; S -S] is singular
}

TEST(WrenchMeasures, SingleContactAndEmptySetsAreNotForceClosure) {
  WrenchParams p;
  WrenchMeasures m = wrench_measures({contact({0, 0, 1}, {0, 0, -1})}, p);
  EXPECT_FALSE(m.force_closure);
  EXPECT_EQ(m.epsilon_l1, 0.0);
  EXPECT_EQ(m.min_singular_value, 0.0);
  m = wrench_measures({}, p);
  EXPECT_FALSE(m.force_closure);
}

TEST(WrenchMeasures, DegenerateSetsDoNotCrash) {
  for (const bool volume : {true, false}) {  // the whole hull, and the nearest-facet search
    SCOPED_TRACE(volume ? "whole hull" : "nearest-facet search");
    WrenchParams p;
    p.compute_volume = volume;
    // Collinear contacts, same normal.
    std::vector<Contact> line;
    for (int i = 0; i < 5; ++i) line.push_back(contact({0.01 * i, 0, 0}, {0, 0, 1}));
    EXPECT_FALSE(wrench_measures(line, p).force_closure);
    // Coplanar contacts all pushing the same way: full-dimensional hull, origin outside.
    std::vector<Contact> plane;
    for (int i = 0; i < 6; ++i) plane.push_back(contact({std::cos(i), std::sin(i), 0}, {0, 0, 1}));
    const WrenchMeasures m = wrench_measures(plane, p);
    EXPECT_FALSE(m.force_closure);
    EXPECT_EQ(m.epsilon_l1, 0.0);
    // Every contact twice: the same L1 measures as once. (The Linf hull is left out here: eight
    // contacts, each its own finger, make a Minkowski sum of 9^8 points pruned step by step,
    // seconds of 6-D hulls per call, and the duplicates add nothing the L1 hull does not see.)
    std::vector<Contact> box = opposed_box_patches(), twice = box;
    twice.insert(twice.end(), box.begin(), box.end());
    WrenchParams l1_only = p;
    l1_only.compute_linf = false;
    const WrenchMeasures once_m = wrench_measures(box, l1_only), twice_m = wrench_measures(twice, l1_only);
    EXPECT_NEAR(twice_m.epsilon_l1, once_m.epsilon_l1, 1e-12);
    EXPECT_TRUE(twice_m.force_closure);
    if (volume) {
      EXPECT_NEAR(twice_m.gws_volume_l1, once_m.gws_volume_l1, 1e-12);
    }
    // Repeated identical contacts, zero friction (all edges equal), a zero normal.
    p.friction = 0;
    EXPECT_FALSE(wrench_measures(std::vector<Contact>(8, contact({1, 0, 0}, {-1, 0, 0})), p).force_closure);
    Contact zero;
    zero.normal = Eigen::Vector3d::Zero();
    EXPECT_FALSE(wrench_measures({zero, zero, zero}, p).force_closure);
  }
}

TEST(WrenchMeasures, GraspMatrixSingularValuesByHand) {
  // r = e_x, e_y, e_z (c = 0, rho = 1): G G^T = [3I, -S; S, 2I], S = [(1,1,1)]x, whose
  // eigenvalues are 3, 2 and (5 +- sqrt 13)/2 (twice each).
  WrenchParams p;
  p.compute_linf = false;
  const WrenchMeasures m = wrench_measures(
      {contact({1, 0, 0}, {-1, 0, 0}), contact({0, 1, 0}, {0, -1, 0}), contact({0, 0, 1}, {0, 0, -1})}, p);
  const double lo = std::sqrt((5 - std::sqrt(13.0)) / 2), hi = std::sqrt((5 + std::sqrt(13.0)) / 2);
  EXPECT_NEAR(m.min_singular_value, lo, 1e-12);
  EXPECT_NEAR(m.isotropy, lo / hi, 1e-12);
  // The torque scale divides the moment arms: rho = 2 halves r.
  p.torque_scale = 2;
  const WrenchMeasures h = wrench_measures(
      {contact({1, 0, 0}, {-1, 0, 0}), contact({0, 1, 0}, {0, -1, 0}), contact({0, 0, 1}, {0, 0, -1})}, p);
  EXPECT_NE(h.min_singular_value, m.min_singular_value);
}

TEST(WrenchMeasures, LinfWorkBoundGivesNaNNotAHang) {
  WrenchParams p;
  p.linf_max_points = 100;  // 3 contacts need 9 * 81 points before pruning
  const WrenchMeasures m = wrench_measures(three_at_120(), p);
  EXPECT_TRUE(m.force_closure);
  EXPECT_TRUE(std::isnan(m.epsilon_linf));
}

TEST(WrenchMeasures, ConcurrentCallsAgree) {
  WrenchParams p;
  p.torque_scale = 0.05;
  p.compute_linf = false;
  const auto cs = opposed_box_patches();
  const WrenchMeasures ref = wrench_measures(cs, p);
  std::vector<double> eps(4, 0.0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int r = 0; r < 5; ++r) eps[t] = wrench_measures(cs, p).epsilon_l1;
    });
  for (auto& th : threads) th.join();
  for (double e : eps) EXPECT_EQ(e, ref.epsilon_l1);
}
