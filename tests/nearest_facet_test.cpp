// The fast epsilon_l1 (the nearest-facet search, src/grasp/nearest_facet.cpp) against the whole
// Qhull hull it replaces in maps (WrenchParams::compute_volume), and on polytopes whose nearest
// facet is known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <random>
#include <string>

#include "grasp/nearest_facet.hpp"
#include "graspmap/wrench.hpp"

using namespace graspmap;
using detail::NearestFacetSearch;
using detail::Wrench6;

namespace {

// k patches of 4 contacts around a cylinder of radius 0.033 (a soup can), normals tilted by
// `noise` (standard deviation of each component before normalising), as a map's cells give.
std::vector<Contact> cylinder_grasp(std::mt19937& rng, int patches, double noise) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> n(0, 1);
  std::vector<Contact> contacts;
  const double height = 0.02 * u(rng), turn = 0.3 * u(rng);
  for (int p = 0; p < patches; ++p) {
    const double a = turn + 2 * M_PI * p / patches;
    for (int c = 0; c < 4; ++c) {
      const double da = 0.25 * u(rng), dz = 0.01 * u(rng);
      const Eigen::Vector3d radial(std::cos(a + da), std::sin(a + da), 0);
      Contact contact;
      contact.position = 0.033 * radial + Eigen::Vector3d(0, 0, height + dz);
      contact.normal = (-radial + noise * Eigen::Vector3d(n(rng), n(rng), n(rng))).normalized();
      contacts.push_back(contact);
    }
  }
  return contacts;
}

WrenchParams fast(WrenchParams p) {
  p.compute_volume = false;
  return p;
}

// The fast path's force closure and epsilon_l1 against the whole hull's, over many grasps.
void expect_fast_matches_whole_hull(int patches, double noise, double friction, int edges, int grasps) {
  std::mt19937 rng(7 + patches * 100 + edges);
  WrenchParams whole;
  whole.friction = friction;
  whole.cone_edges = edges;
  whole.torque_scale = 0.05;
  whole.compute_linf = false;
  WrenchWorkspace workspace;
  int closures = 0;
  for (int i = 0; i < grasps; ++i) {
    const std::vector<Contact> contacts = cylinder_grasp(rng, patches, noise);
    const WrenchMeasures a = wrench_measures(contacts, {}, whole, workspace);
    const WrenchMeasures b = wrench_measures(contacts, {}, fast(whole), workspace);
    ASSERT_EQ(a.force_closure, b.force_closure) << "grasp " << i;
    EXPECT_NEAR(a.epsilon_l1, b.epsilon_l1, 1e-9) << "grasp " << i;
    EXPECT_EQ(a.min_singular_value, b.min_singular_value);
    EXPECT_TRUE(std::isnan(b.gws_volume_l1));
    EXPECT_GT(a.gws_volume_l1, 0);
    closures += a.force_closure;
  }
  EXPECT_GT(closures, 0);  // the comparison covered grasps with epsilon > 0
}

// conv(centre +- e_i), i = 1..6.
std::vector<Wrench6> cross_polytope(const Wrench6& centre) {
  std::vector<Wrench6> points;
  for (int i = 0; i < 6; ++i)
    for (double s : {-1.0, 1.0}) points.push_back(centre + s * Wrench6::Unit(i));
  return points;
}

std::optional<double> lowest_offset(const std::vector<Wrench6>& points) {
  NearestFacetSearch search;
  return search.lowest_offset(points, 1e-10);
}

}  // namespace

struct GraspFamily {
  const char* name;
  int patches;
  double noise, friction;
  int edges, grasps;
};

// Printed by its name: GoogleTest would otherwise list the parameter as its raw bytes, the
// name's pointer among them, so that the test names ctest discovers change from run to run.
void PrintTo(const GraspFamily& f, std::ostream* os) { *os << f.name; }

class FastEpsilonOn : public testing::TestWithParam<GraspFamily> {};

TEST_P(FastEpsilonOn, MatchesTheWholeHull) {
  const GraspFamily& f = GetParam();
  expect_fast_matches_whole_hull(f.patches, f.noise, f.friction, f.edges, f.grasps);
}

INSTANTIATE_TEST_SUITE_P(
    Grasps, FastEpsilonOn,
    testing::Values(GraspFamily{"TwoPatches", 2, 0.05, 0.5, 8, 60},
                    GraspFamily{"ExactlyRadialNormals", 2, 0, 0.5, 8, 40},
                    GraspFamily{"ScatteredNormals", 2, 0.5, 0.5, 8, 40},
                    GraspFamily{"ThreePatches", 3, 0.05, 0.5, 8, 15},
                    GraspFamily{"LowFrictionFewEdges", 2, 0.05, 0.2, 4, 60},
                    // mu = 0.05 and normals tilted by up to ~60 degrees: most of these grasps slip.
                    GraspFamily{"MostlyWithoutForceClosure", 2, 0.8, 0.05, 6, 60}),
    [](const testing::TestParamInfo<GraspFamily>& info) { return std::string(info.param.name); });

TEST(FastEpsilon, OpposedPatchesOnABoxAgreeWithTheWholeHull) {
  // Exactly symmetric: many wrenches on one facet plane (the degenerate case of the search).
  std::vector<Contact> contacts;
  for (int s : {-1, 1})
    for (int i = 0; i < 4; ++i) {
      Contact c;
      c.position = {0.03 * s, i & 1 ? 0.01 : -0.01, i & 2 ? 0.01 : -0.01};
      c.normal = {-double(s), 0, 0};
      contacts.push_back(c);
    }
  WrenchParams p;
  p.torque_scale = 0.03;
  p.compute_linf = false;
  const WrenchMeasures a = wrench_measures(contacts, p);
  const WrenchMeasures b = wrench_measures(contacts, fast(p));
  ASSERT_TRUE(a.force_closure && b.force_closure);
  EXPECT_NEAR(a.epsilon_l1, b.epsilon_l1, 1e-9);
}

TEST(FastEpsilon, FlatSetsAreNotForceClosure) {
  // Two point contacts: no torque about their line, so the wrenches span 5 dimensions.
  std::vector<Contact> two(2);
  two[0].position = {-0.03, 0, 0};
  two[0].normal = {1, 0, 0};
  two[1].position = {0.03, 0, 0};
  two[1].normal = {-1, 0, 0};
  const WrenchMeasures m = wrench_measures(two, fast(WrenchParams{}));
  EXPECT_FALSE(m.force_closure);
  EXPECT_EQ(m.epsilon_l1, 0.0);
  EXPECT_EQ(m.gws_volume_l1, 0.0);  // flat: known to be 0, not "not computed"
}

TEST(NearestFacetSearch, CrossPolytopeIsOneOverRootSix) {
  // conv(+-e_i): the facets x . s = 1 for sign vectors s, at distance 1 / sqrt(6).
  const std::optional<double> d = lowest_offset(cross_polytope(Wrench6::Zero()));
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(*d, 1 / std::sqrt(6.0), 1e-12);
}

TEST(NearestFacetSearch, SimplexAroundTheOriginByHand) {
  // The simplex with vertices -e_1..-e_6 and (1,...,1) (centroid: the origin). Its facet
  // through the -e_i has offset 1/sqrt(6) (normal -(1,...,1)/sqrt(6)); the one through (1,...,1)
  // and every -e_i but -e_j has normal n with n_i = -c (i != j) and, from n . (1,...,1) = c,
  // n_j = 6c: unit normal (6 e_j - sum_{i != j} e_i) / sqrt(41), offset 1 / sqrt(41), the nearest.
  std::vector<Wrench6> points;
  for (int i = 0; i < 6; ++i) points.push_back(-Wrench6::Unit(i));
  points.push_back(Wrench6::Ones());
  const std::optional<double> d = lowest_offset(points);
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(*d, 1 / std::sqrt(41.0), 1e-12);
}

TEST(NearestFacetSearch, OriginOutsideStopsAtASeparatingPlane) {
  const std::optional<double> d = lowest_offset(cross_polytope(3 * Wrench6::Unit(0)));
  ASSERT_TRUE(d.has_value());
  EXPECT_LE(*d, 1e-10);
}

TEST(NearestFacetSearch, FlatOrTooFewPointsGiveNoAnswer) {
  NearestFacetSearch search;
  std::vector<Wrench6> few(6, Wrench6::Zero());
  EXPECT_FALSE(search.lowest_offset(few, 1e-10).has_value());
  std::vector<Wrench6> flat;  // 20 points in the hyperplane x_5 = 0
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 20; ++i) {
    Wrench6 w;
    for (int k = 0; k < 5; ++k) w(k) = n(rng);
    w(5) = 0;
    flat.push_back(w);
  }
  EXPECT_FALSE(search.lowest_offset(flat, 1e-10).has_value());
}

TEST(NearestFacetSearch, RepeatedCallsOnOneSearchGiveTheSameBits) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0, 1);
  std::vector<Wrench6> points;
  for (int i = 0; i < 64; ++i) {
    Wrench6 w;
    for (int k = 0; k < 6; ++k) w(k) = n(rng);
    points.push_back(w);
  }
  NearestFacetSearch a, b;
  const std::optional<double> first = a.lowest_offset(points, 1e-10);
  ASSERT_TRUE(first.has_value());
  EXPECT_GT(*first, 0);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(a.lowest_offset(points, 1e-10), first);
  EXPECT_EQ(b.lowest_offset(points, 1e-10), first);
}
