// SO(3) Hopf grid and the map grid (so3_grid.hpp, grid.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <numbers>
#include <set>

#include "graspmap/error.hpp"
#include "graspmap/grid.hpp"
#include "graspmap/so3_grid.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

double angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return 2.0 * std::acos(std::min(1.0, std::abs(a.dot(b))));
}

double min_pairwise_angle(const std::vector<Eigen::Quaterniond>& g) {
  double best = 10;
  for (std::size_t i = 0; i < g.size(); ++i)
    for (std::size_t j = i + 1; j < g.size(); ++j) best = std::min(best, angle(g[i], g[j]));
  return best;
}

TEST(So3Grid, ValidCounts) {
  for (int n : {72, 576, 4608, 36864, 294912}) EXPECT_TRUE(is_valid_orientation_count(n)) << n;
  for (int n : {0, 1, -72, 71, 73, 96, 100, 144, 288, 1152, 2304, 9216})
    EXPECT_FALSE(is_valid_orientation_count(n)) << n;
}

// ------------------------------------------------------------------------------------------
// Aligned grids: the Hopf grid plus the axis-aligned rotations it lacks
// ------------------------------------------------------------------------------------------

// True when every entry of R is 0 or +-1 (to 1e-12): its columns are signed coordinate axes.
bool axis_aligned(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  for (int i = 0; i < 9; ++i) {
    const double v = std::abs(r(i / 3, i % 3));
    if (v > 1e-12 && std::abs(v - 1) > 1e-12) return false;
  }
  return true;
}

TEST(So3Grid, AxisAlignedRotationsAreTheCubeGroup) {
  const auto rots = axis_aligned_rotations();
  ASSERT_EQ(rots.size(), 24u);
  EXPECT_GT(min_pairwise_angle(rots), std::numbers::pi / 2 - 1e-9);  // the 24 are distinct
  for (const auto& q : rots) {
    EXPECT_TRUE(axis_aligned(q));
    EXPECT_NEAR(q.norm(), 1.0, 1e-14);
    EXPECT_GE(q.w(), 0.0);
  }
  // Documented order: approach +z first, closing +x first: the identity; the second has the
  // closing axis along -x (a half turn about z).
  EXPECT_LT(angle(rots[0], Eigen::Quaterniond::Identity()), 1e-12);
  EXPECT_TRUE((rots[1].toRotationMatrix() * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitX()));
  // Approach axis (z column) of rotation 8: +x; of 23: -y.
  EXPECT_TRUE((rots[8].toRotationMatrix().col(2)).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE((rots[23].toRotationMatrix().col(2)).isApprox(-Eigen::Vector3d::UnitY()));
}

TEST(So3Grid, AlignedGridAddsTheMissingAxisRotations) {
  // The 72-grid's four horizontal approach directions lie along +-x, +-y, and two of their six
  // roll angles put the closing axis on an axis too (approach +-x closing +-y, approach +-y
  // closing +-z): 8 of the 24 axis rotations are in it. From level 1 on the equatorial ring is
  // shifted by half a pixel: none are.
  for (auto [hopf, aligned] : {std::pair{72, 88}, std::pair{576, 600}, std::pair{4608, 4632}}) {
    EXPECT_TRUE(is_valid_orientation_count(aligned)) << aligned;
    const auto base = hopf_grid(hopf);
    const auto grid = orientation_grid(aligned);
    ASSERT_EQ(grid.size(), std::size_t(aligned));
    for (int i = 0; i < hopf; ++i) EXPECT_EQ(grid[std::size_t(i)].coeffs(), base[std::size_t(i)].coeffs());
    int in_base = 0;
    for (const auto& q : base) in_base += axis_aligned(q);
    EXPECT_EQ(in_base, hopf == 72 ? 8 : 0) << hopf;
    for (int i = hopf; i < aligned; ++i) EXPECT_TRUE(axis_aligned(grid[std::size_t(i)])) << i;
    if (hopf == 72) {  // which 8: approach (z column) +-x with closing (x column) +-y, +-y with +-z
      for (const auto& q : base) {
        if (!axis_aligned(q)) continue;
        const Eigen::Matrix3d r = q.toRotationMatrix();
        const bool x_then_y = std::abs(r(0, 2)) > 1 - 1e-12 && std::abs(r(1, 0)) > 1 - 1e-12;
        const bool y_then_z = std::abs(r(1, 2)) > 1 - 1e-12 && std::abs(r(2, 0)) > 1 - 1e-12;
        EXPECT_TRUE(x_then_y || y_then_z) << q.coeffs().transpose();
      }
    }
    // All 24 axis rotations are now present, each once.
    for (const auto& a : axis_aligned_rotations()) {
      int found = 0;
      for (const auto& q : grid) found += angle(a, q) < 1e-9;
      EXPECT_EQ(found, 1);
    }
    EXPECT_EQ(orientation_grid(hopf).size(), std::size_t(hopf));
  }
  EXPECT_THROW(orientation_grid(96), Error);  // 72 + 24 double-counts the 8 shared rotations
  EXPECT_THROW(hopf_grid(88), Error);         // hopf_grid itself stays the pure Hopf grid
}

TEST(So3Grid, Sizes) {
  EXPECT_EQ(hopf_grid(72).size(), 72u);
  EXPECT_EQ(hopf_grid(576).size(), 576u);
  EXPECT_EQ(hopf_grid(4608).size(), 4608u);
}

TEST(So3Grid, InvalidCountListsValidOnes) {
  const std::string msg = test::error_message([] { orientation_grid(100); });
  EXPECT_NE(msg.find("72 (+ axes: 88), 576 (+ axes: 600), 4608 (+ axes: 4632)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("got 100"), std::string::npos) << msg;
  EXPECT_THROW(hopf_grid(0), Error);
  EXPECT_THROW(hopf_grid(144), Error);
}

TEST(So3Grid, UnitQuaternionsWithNonNegativeW) {
  for (int n : {72, 576, 4608}) {
    for (const Eigen::Quaterniond& q : hopf_grid(n)) {
      EXPECT_NEAR(q.norm(), 1.0, 1e-14);
      EXPECT_GE(q.w(), 0.0);
    }
  }
}

TEST(So3Grid, NoDuplicatesMinimumSeparation) {
  // Measured: 1.017 (72), 0.486 (576), 0.221 (4608) rad; q and -q are the same rotation.
  EXPECT_GT(min_pairwise_angle(hopf_grid(72)), 0.9);
  EXPECT_GT(min_pairwise_angle(hopf_grid(576)), 0.45);
  EXPECT_GT(min_pairwise_angle(hopf_grid(4608)), 0.2);
}

TEST(So3Grid, CoveringRadiusIsReasonableAndHalvesPerLevel) {
  const double r0 = covering_radius(hopf_grid(72));
  const double r1 = covering_radius(hopf_grid(576));
  const double r2 = covering_radius(hopf_grid(4608));
  // Measured (docs/so3-grid.md): about 0.97, 0.48, 0.23 rad.
  EXPECT_GT(r0, 0.8);
  EXPECT_LT(r0, 1.1);
  EXPECT_LT(r1, r0);
  EXPECT_LT(r2, r1);
  EXPECT_NEAR(r1 / r0, 0.5, 0.1);
  EXPECT_NEAR(r2 / r1, 0.5, 0.1);
  // Lower bound for any 72-point set: 72 balls of radius r must cover SO(3), whose ball of
  // radius r has volume fraction (r - sin r) / pi.
  EXPECT_GT((r0 - std::sin(r0)) / std::numbers::pi * 72, 1.0);
  // A covering radius estimate is a maximum over samples: deterministic for a fixed seed.
  EXPECT_EQ(r0, covering_radius(hopf_grid(72)));
}

TEST(So3Grid, CoveringRadiusOfOneRotationIsLarge) {
  // One rotation: the farthest rotation is pi away.
  const double r = covering_radius({Eigen::Quaterniond::Identity()}, 20000);
  EXPECT_GT(r, 2.8);
  EXPECT_LE(r, std::numbers::pi + 1e-12);
  EXPECT_THROW(covering_radius({}, 10), Error);
}

TEST(So3Grid, DeterministicOrder) {
  const auto a = hopf_grid(576), b = hopf_grid(576);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(std::memcmp(a[i].coeffs().data(), b[i].coeffs().data(), 4 * sizeof(double)), 0) << i;
}

TEST(So3Grid, FirstRotationMatchesDocumentedFormula) {
  // Index 0: HEALPix Nside 1, ring 1, pixel 1: z = 2/3, phi = pi/4; psi_0 = pi/6.
  const double theta = std::acos(2.0 / 3.0), phi = std::numbers::pi / 4, psi = std::numbers::pi / 6;
  const Eigen::Quaterniond expected = Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()) *
                                      Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(psi - phi, Eigen::Vector3d::UnitZ());
  const Eigen::Quaterniond q = hopf_grid(72)[0];
  EXPECT_LT(angle(q, expected), 1e-12);
  // The paper's Hopf coordinates (x1..x4) of (theta, -phi, psi), taken as (w, x, y, z) =
  // (x1, x4, x3, x2).
  const double x1 = std::cos(theta / 2) * std::cos(psi / 2), x2 = std::cos(theta / 2) * std::sin(psi / 2);
  const double x3 = std::sin(theta / 2) * std::cos(-phi + psi / 2);
  const double x4 = std::sin(theta / 2) * std::sin(-phi + psi / 2);
  EXPECT_NEAR(std::abs(q.w() * x1 + q.x() * x4 + q.y() * x3 + q.z() * x2), 1.0, 1e-12);
}

TEST(So3Grid, ApproachAxesAreHealpixCentresAndRollsAreEvenlySpaced) {
  const auto g = hopf_grid(72);
  // 12 approach directions, 6 consecutive rotations each, turning by 60 degrees about it.
  std::set<long> z_levels;
  for (int p = 0; p < 12; ++p) {
    const Eigen::Vector3d axis = g[std::size_t(6 * p)] * Eigen::Vector3d::UnitZ();
    z_levels.insert(std::lround(axis.z() * 3));  // HEALPix Nside 1: z in {2/3, 0, -2/3}
    for (int k = 0; k < 6; ++k) {
      const Eigen::Quaterniond& q = g[std::size_t(6 * p + k)];
      EXPECT_LT((q * Eigen::Vector3d::UnitZ() - axis).norm(), 1e-12);
      if (k > 0) {
        const Eigen::Quaterniond step = g[std::size_t(6 * p + k - 1)].conjugate() * q;
        EXPECT_NEAR(angle(step, Eigen::Quaterniond::Identity()), std::numbers::pi / 3, 1e-12);
        EXPECT_LT((step * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
      }
    }
  }
  EXPECT_EQ(z_levels, (std::set<long>{-2, 0, 2}));
}

TEST(So3Grid, NearUniformSecondMoment) {
  // For a uniform distribution on SO(3), E[q q^T] = I/4; a near-uniform grid comes close.
  for (int n : {72, 576, 4608}) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
    for (const Eigen::Quaterniond& q : hopf_grid(n)) {
      const Eigen::Vector4d v(q.w(), q.x(), q.y(), q.z());
      m += v * v.transpose();
    }
    m /= n;
    EXPECT_LT((m - Eigen::Matrix4d::Identity() / 4).cwiseAbs().maxCoeff(), 0.02) << n;
  }
}

// ------------------------------------------------------------------------------------------
// GridSpec / make_grid
// ------------------------------------------------------------------------------------------

TEST(GridSpec, VoxelIndexRoundTrip) {
  GridSpec g;
  g.dims = Eigen::Vector3i(7, 5, 3);
  g.origin = Eigen::Vector3d(-0.1, 0.2, 0.3);
  g.resolution = 0.01;
  std::int64_t expected = 0;
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 7; ++x) {
        const Eigen::Vector3i v(x, y, z);
        const std::int64_t i = g.voxel_index(v);
        EXPECT_EQ(i, expected++);  // x fastest
        EXPECT_EQ(g.voxel_coords(i), v);
        EXPECT_TRUE(g.voxel_center(i).isApprox(g.origin + 0.01 * v.cast<double>()));
      }
  EXPECT_EQ(g.voxel_count(), 105);
  EXPECT_EQ(g.cell_count(), 105 * 72);
  EXPECT_EQ(g.cell_id(4, 3), 4 * 72 + 3);
}

TEST(GridSpec, LargeIndicesDoNotOverflow) {
  GridSpec g;
  g.dims = Eigen::Vector3i(5000, 4000, 3000);
  const Eigen::Vector3i v(4999, 3999, 2999);
  const std::int64_t i = g.voxel_index(v);
  EXPECT_EQ(i, g.voxel_count() - 1);
  EXPECT_EQ(g.voxel_coords(i), v);
}

TEST(GridMake, KnownBox) {
  const Eigen::AlignedBox3d box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, 0.05, 0.02));
  const GridSpec g = make_grid(box, 0.01, 0.01, 576);
  // Grown box: [-0.01, 0.11] x [-0.01, 0.06] x [-0.01, 0.03]: 12 x 7 x 4 voxels of 1 cm.
  EXPECT_EQ(g.dims, Eigen::Vector3i(12, 7, 4));
  EXPECT_TRUE(g.origin.isApprox(Eigen::Vector3d(-0.005, -0.005, -0.005), 1e-12));
  EXPECT_EQ(g.resolution, 0.01);
  EXPECT_EQ(g.orientation_count, 576);
  EXPECT_EQ(g.cell_count(), 12 * 7 * 4 * 576);
  // The last voxel's far face reaches the grown box's max corner.
  const Eigen::Vector3d far = g.voxel_center(g.voxel_count() - 1).array() + 0.005;
  EXPECT_TRUE(far.isApprox(Eigen::Vector3d(0.11, 0.06, 0.03), 1e-9));
}

TEST(GridMake, PartialVoxelRoundsUpAndPointBoxHasOneVoxel) {
  const Eigen::AlignedBox3d box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.033, 0.0, 0.01));
  const GridSpec g = make_grid(box, 0.0, 0.01, 72);
  EXPECT_EQ(g.dims, Eigen::Vector3i(4, 1, 1));
  EXPECT_TRUE(g.origin.isApprox(Eigen::Vector3d(0.005, 0.005, 0.005), 1e-12));
}

TEST(GridMake, BadResolutionNamesTheOption) {
  const Eigen::AlignedBox3d box(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  EXPECT_EQ(test::error_message([&] { make_grid(box, 0.1, -1, 72); }),
            "MapParams::resolution: must be > 0, got -1");
  EXPECT_EQ(test::error_message([&] { make_grid(box, 0.1, 0, 72); }),
            "MapParams::resolution: must be > 0, got 0");
  EXPECT_EQ(test::error_message([&] { make_grid(box, 0.1, std::nan(""), 72); }),
            "MapParams::resolution: must be > 0, got nan");
  EXPECT_EQ(test::error_message([&] { make_grid(box, 0.1, INFINITY, 72); }),
            "MapParams::resolution: must be > 0, got inf");
}

TEST(GridMake, BadOrientationCountListsValidOnes) {
  const Eigen::AlignedBox3d box(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  const std::string msg = test::error_message([&] { make_grid(box, 0.1, 0.01, 100); });
  EXPECT_EQ(msg.rfind("MapParams::orientations:", 0), 0u) << msg;
  EXPECT_NE(msg.find("72 * 8^l"), std::string::npos) << msg;
  EXPECT_NE(msg.find("got 100"), std::string::npos) << msg;
}

TEST(GridMake, AbsurdGridIsRefused) {
  const Eigen::AlignedBox3d box(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  const std::string msg = test::error_message([&] { make_grid(box, 0.0, 1e-4, 72); });  // 7.2e13 cells
  EXPECT_NE(msg.find("grid of 7.2e+13 cells exceeds the limit"), std::string::npos) << msg;
  EXPECT_NE(msg.find("raise MapParams::resolution"), std::string::npos) << msg;
  // A long thin box whose voxels along one axis overflow int.
  const Eigen::AlignedBox3d thin(Eigen::Vector3d::Zero(), Eigen::Vector3d(1e4, 0, 0));
  EXPECT_THROW(make_grid(thin, 0.0, 1e-6, 72, std::int64_t(1) << 62), Error);
  // The limit is inclusive.
  EXPECT_NO_THROW(make_grid(box, 0.0, 0.5, 72, 8 * 72));
  EXPECT_THROW(make_grid(box, 0.0, 0.5, 72, 8 * 72 - 1), Error);
}

TEST(GridMake, EmptyBoundsAndBadMarginAreRefused) {
  EXPECT_THROW(make_grid(Eigen::AlignedBox3d(), 0.1, 0.01, 72), Error);
  const Eigen::AlignedBox3d box(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  EXPECT_THROW(make_grid(box, -0.1, 0.01, 72), Error);
}

}  // namespace
}  // namespace graspmap
