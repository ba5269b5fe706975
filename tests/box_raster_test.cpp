// The exact box rasteriser's fast column bounds (products by reciprocals, checked against the
// cell centres) give the cells of its definition (the division form) for every column.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "graspmap/so3_grid.hpp"
#include "gripper/box_raster.hpp"

namespace graspmap {
namespace {

struct Span {
  int x, y, z0, z1;
  bool operator==(const Span&) const = default;
};

std::vector<Span> fast_spans(const GridFrame& grid, const Eigen::Matrix3d& rotation,
                             const Eigen::Vector3d& origin, const LocalBox& box) {
  std::vector<Span> spans;
  rasterise_oriented_box(grid, rotation, origin, box, [&](int x, int y, int z0, int z1) {
    spans.push_back({x, y, z0, z1});
  });
  return spans;
}

std::vector<Span> divided_spans(const GridFrame& grid, const Eigen::Matrix3d& rotation,
                                const Eigen::Vector3d& origin, const LocalBox& box) {
  std::vector<Span> spans;
  Eigen::Vector3d lo, hi;
  Eigen::Vector3i vlo, vhi;
  if (!detail::box_bounds(grid, rotation, origin, box, lo, hi, vlo, vhi)) return spans;
  const detail::ExactColumns columns(grid, rotation, origin, box, lo, hi, vlo, vhi);
  for (int y = vlo.y(); y <= vhi.y(); ++y)
    for (int x = vlo.x(); x <= vhi.x(); ++x) {
      int z0, z1;
      if (columns.divided(grid.first_center.x() + grid.step * x, grid.first_center.y() + grid.step * y, z0,
                          z1))
        spans.push_back({x, y, z0, z1});
    }
  return spans;
}

TEST(BoxRaster, ExactColumnsMatchTheDivisionFormOnRandomAndAlignedBoxes) {
  const GridFrame grid{{-0.1, -0.12, -0.09}, 0.005, {41, 47, 39}};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Matrix3d> rotations;
  for (const Eigen::Quaterniond& q : orientation_grid(88)) rotations.push_back(q.toRotationMatrix());
  for (int k = 0; k < 40; ++k)
    rotations.push_back(Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix());
  std::size_t cells = 0, columns = 0;
  for (const Eigen::Matrix3d& rotation : rotations)
    for (int k = 0; k < 6; ++k) {
      // Origins and bounds on multiples of the step (cell centres on the faces) and random ones.
      const bool on_grid = k % 2 == 0;
      const Eigen::Vector3d origin = on_grid ? Eigen::Vector3d(0.005 * (k - 2), -0.01, 0.015)
                                             : Eigen::Vector3d(0.03 * u(rng), 0.03 * u(rng), 0.03 * u(rng));
      const LocalBox box = on_grid ? LocalBox{{-0.005, -0.01, -0.02}, {0.085, 0.01, 0.02}}
                                   : LocalBox{{-0.004 + 0.001 * u(rng), -0.011, -0.019},
                                              {0.0855 + 0.001 * u(rng), 0.011, 0.0187}};
      const std::vector<Span> fast = fast_spans(grid, rotation, origin, box);
      ASSERT_EQ(fast, divided_spans(grid, rotation, origin, box)) << "rotation\n" << rotation;
      columns += fast.size();
      for (const Span& s : fast) cells += std::size_t(s.z1 - s.z0 + 1);
    }
  EXPECT_GT(columns, 10000u);
  EXPECT_GT(cells, 50000u);
}

}  // namespace
}  // namespace graspmap
