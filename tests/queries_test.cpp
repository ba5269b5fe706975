// Map queries (queries.hpp): best cells, summaries, map comparison, poses.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "graspmap/error.hpp"
#include "graspmap/queries.hpp"
#include "graspmap/so3_grid.hpp"

namespace graspmap {
namespace {

GridSpec small_grid() {
  GridSpec g;
  g.origin = Eigen::Vector3d(-0.05, -0.05, 0);
  g.resolution = 0.01;
  g.dims = Eigen::Vector3i(10, 10, 5);
  g.orientation_count = 72;
  return g;
}

MapCell cell(const GridSpec& g, std::int64_t id, double grade) {
  static const std::vector<Eigen::Quaterniond> rots = hopf_grid(72);
  MapCell c;
  c.cell_id = id;
  c.position = g.voxel_center(id / g.orientation_count);
  c.rotation = rots[std::size_t(id % g.orientation_count)];
  c.measures.fill(0.5);
  c.measures[kGrade] = grade;
  c.finger_support = {10, 12};
  c.finger_travel = {0.01f, 0.02f};
  return c;
}

/// A map with the given (cell_id, grade) pairs, sorted by cell_id.
GraspMap make_map(const std::vector<std::pair<std::int64_t, double>>& cells) {
  GraspMap m;
  m.grid = small_grid();
  m.finger_count = 2;
  for (const auto& [id, grade] : cells) m.cells.push_back(cell(m.grid, id, grade));
  std::sort(m.cells.begin(), m.cells.end(),
            [](const MapCell& a, const MapCell& b) { return a.cell_id < b.cell_id; });
  m.counts.cells_graspable = std::int64_t(m.cells.size());
  return m;
}

std::vector<std::int64_t> ids(const std::vector<const MapCell*>& cells) {
  std::vector<std::int64_t> out;
  for (const MapCell* c : cells) out.push_back(c->cell_id);
  return out;
}

TEST(Queries, BestCellsOrderAndTies) {
  const GraspMap m = make_map({{5, 0.5},
                               {1, 0.9},
                               {9, 0.9},
                               {3, 0.2},
                               {7, 0.9},
                               {2, 0.5},
                               {4, std::numeric_limits<double>::quiet_NaN()}});
  EXPECT_EQ(ids(best_cells(m, 3)), (std::vector<std::int64_t>{1, 7, 9}));
  EXPECT_EQ(ids(best_cells(m, 5)), (std::vector<std::int64_t>{1, 7, 9, 2, 5}));
  EXPECT_EQ(ids(best_cells(m, 100)), (std::vector<std::int64_t>{1, 7, 9, 2, 5, 3, 4}));  // NaN last
  EXPECT_TRUE(best_cells(m, 0).empty());
  EXPECT_TRUE(best_cells(m, -3).empty());
  EXPECT_TRUE(best_cells(GraspMap{}, 5).empty());
  // Pointers point into the map.
  EXPECT_EQ(best_cells(m, 1)[0], &m.cells[0]);
}

TEST(Queries, TiesGoToTheMoreCentredGrasp) {
  // Equal grades: the smaller push first (a NaN push, from an older map, counts as 0), then the
  // lower cell id.
  GraspMap m = make_map({{1, 0.9}, {2, 0.9}, {3, 0.9}, {4, 0.9}, {5, 0.95}});
  m.cells[0].measures[kPush] = 0.008;
  m.cells[1].measures[kPush] = 0.002;
  m.cells[2].measures[kPush] = std::numeric_limits<double>::quiet_NaN();
  m.cells[3].measures[kPush] = 0.002;
  m.cells[4].measures[kPush] = 0.02;  // a better grade wins whatever its push
  EXPECT_EQ(ids(best_cells(m, 5)), (std::vector<std::int64_t>{5, 3, 2, 4, 1}));
}

TEST(Queries, FindCell) {
  const GraspMap m = make_map({{5, 0.5}, {1, 0.9}, {9, 0.9}});
  ASSERT_NE(find_cell(m, 9), nullptr);
  EXPECT_EQ(find_cell(m, 9)->cell_id, 9);
  EXPECT_EQ(find_cell(m, 4), nullptr);
}

TEST(Queries, SummaryHistogramAndTop) {
  GraspMap m = make_map({{1, 0.0}, {2, 0.05}, {3, 0.1}, {4, 0.55}, {5, 0.99}, {6, 1.0}, {7, 0.95}});
  m.counts = {36000, 30000, 2000, 7};
  m.timings = {{"evaluate", 1.5}};
  const MapSummary s = summarize(m, 2);
  EXPECT_EQ(s.cells, 7);
  EXPECT_EQ(s.counts.cells_in_grid, 36000);
  EXPECT_EQ(s.counts.cells_graspable, 7);
  const std::array<std::int64_t, 10> expected{2, 1, 0, 0, 0, 1, 0, 0, 0, 3};
  EXPECT_EQ(s.grade_histogram, expected);
  EXPECT_DOUBLE_EQ(s.grade_min, 0.0);
  EXPECT_DOUBLE_EQ(s.grade_max, 1.0);
  EXPECT_NEAR(s.grade_mean, (0.0 + 0.05 + 0.1 + 0.55 + 0.99 + 1.0 + 0.95) / 7, 1e-12);
  ASSERT_EQ(s.top_cells.size(), 2u);
  EXPECT_EQ(s.top_cells[0].cell_id, 6);
  EXPECT_EQ(s.top_cells[1].cell_id, 5);
  EXPECT_EQ(s.timings.at("evaluate"), 1.5);
  const MapSummary empty = summarize(GraspMap{}, 10);
  EXPECT_EQ(empty.cells, 0);
  EXPECT_TRUE(empty.top_cells.empty());
  EXPECT_EQ(empty.grade_mean, 0.0);
}

TEST(Queries, CompareIdenticalMaps) {
  const GraspMap b = make_map({{1, 0.9}, {2, 0.8}, {3, 0.1}});
  const MapComparison c = compare_maps(b, b);
  EXPECT_TRUE(c.same_grid);
  EXPECT_EQ(c.shared, 3);
  EXPECT_EQ(c.recall, 1.0);
  EXPECT_EQ(c.weighted_recall, 1.0);
  EXPECT_EQ(c.top10_recall, 1.0);
  EXPECT_TRUE(c.shared_identical);
  EXPECT_EQ(c.shared_different, 0);
}

TEST(Queries, CompareRecallWeightedAndTop10) {
  // B: 20 cells, ids 0..19, grade id/20 (cell 19 and 18 are the top 10% = 2 cells).
  std::vector<std::pair<std::int64_t, double>> bc;
  for (int i = 0; i < 20; ++i) bc.push_back({i, i / 20.0});
  const GraspMap b = make_map(bc);
  // A: B's even cells (10 shared, includes 18 but not 19) plus 3 cells B lacks.
  std::vector<std::pair<std::int64_t, double>> ac;
  for (int i = 0; i < 20; i += 2) ac.push_back({i, i / 20.0});
  for (int i = 100; i < 103; ++i) ac.push_back({i, 0.5});
  const GraspMap a = make_map(ac);

  const MapComparison c = compare_maps(a, b);
  EXPECT_EQ(c.a_graspable, 13);
  EXPECT_EQ(c.b_graspable, 20);
  EXPECT_EQ(c.shared, 10);
  EXPECT_DOUBLE_EQ(c.recall, 0.5);
  // sum over even i of i/20 = 90/20; over all = 190/20.
  EXPECT_NEAR(c.weighted_recall, 90.0 / 190.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.top10_recall, 0.5);  // 18 found, 19 missing
  EXPECT_TRUE(c.shared_identical);

  // Reversed roles: every cell of A except the 3 extra ones is in B.
  const MapComparison r = compare_maps(b, a);
  EXPECT_EQ(r.shared, 10);
  EXPECT_NEAR(r.recall, 10.0 / 13.0, 1e-12);
  EXPECT_NEAR(r.weighted_recall, 90.0 / 20 / (90.0 / 20 + 1.5), 1e-12);
  // A's top ceil(13 / 10) = 2 cells: 18 (0.9), 16 (0.8), both in B.
  EXPECT_DOUBLE_EQ(r.top10_recall, 1.0);
}

TEST(Queries, CompareTop10IsAtLeastOneCell) {
  const GraspMap b = make_map({{1, 0.2}, {2, 0.9}, {3, 0.4}});
  EXPECT_DOUBLE_EQ(compare_maps(make_map({{1, 0.2}, {3, 0.4}}), b).top10_recall, 0.0);
  EXPECT_DOUBLE_EQ(compare_maps(make_map({{2, 0.9}}), b).top10_recall, 1.0);
}

TEST(Queries, CompareEmptyMaps) {
  const GraspMap empty = make_map({});
  const MapComparison c = compare_maps(make_map({{4, 0.3}}), empty);
  EXPECT_EQ(c.b_graspable, 0);
  // Nothing in B to recall: 0 / 0 is undefined (NaN), not a perfect 1 (issue 14).
  EXPECT_TRUE(std::isnan(c.recall));
  EXPECT_TRUE(std::isnan(c.weighted_recall));
  EXPECT_TRUE(std::isnan(c.top10_recall));
  const MapComparison d = compare_maps(empty, make_map({{4, 0.3}}));
  EXPECT_EQ(d.recall, 0.0);
  EXPECT_EQ(d.weighted_recall, 0.0);
  EXPECT_EQ(d.top10_recall, 0.0);
  // B's grades all 0: weighted recall falls back to recall.
  EXPECT_DOUBLE_EQ(compare_maps(make_map({{1, 0}}), make_map({{1, 0}, {2, 0}})).weighted_recall, 0.5);
}

TEST(Queries, CompareDetectsChangedValues) {
  const GraspMap b = make_map({{1, 0.9}, {2, 0.8}, {3, 0.1}, {4, 0.3}});
  const std::vector<std::function<void(MapCell&)>> changes = {
      [](MapCell& c) { c.measures[kEpsilonL1] = std::nextafter(c.measures[kEpsilonL1], 1.0); },
      [](MapCell& c) { c.measures[kGrade] = 0.80000000001; },
      [](MapCell& c) { c.position.z() += 1e-15; },
      [](MapCell& c) { c.rotation.coeffs() = -c.rotation.coeffs(); },  // same rotation, other bits
      [](MapCell& c) { c.finger_support[1] += 1; },
      [](MapCell& c) { c.finger_travel[0] = std::nextafter(c.finger_travel[0], 1.0f); },
  };
  for (std::size_t k = 0; k < changes.size(); ++k) {
    GraspMap a = b;
    changes[k](a.cells[1]);
    const MapComparison c = compare_maps(a, b);
    EXPECT_EQ(c.shared, 4) << k;
    EXPECT_FALSE(c.shared_identical) << k;
    EXPECT_EQ(c.shared_different, 1) << k;
  }
  // A cell that is only in A does not make the shared cells differ.
  GraspMap a = b;
  a.cells.push_back(cell(a.grid, 50, 0.7));
  EXPECT_TRUE(compare_maps(a, b).shared_identical);
}

TEST(Queries, CompareRefusesDifferentGrids) {
  const GraspMap b = make_map({{1, 0.9}});
  const std::vector<std::function<void(GridSpec&)>> changes = {
      [](GridSpec& g) { g.origin.x() += 0.001; },
      [](GridSpec& g) { g.resolution = 0.02; },
      [](GridSpec& g) { g.dims.z() = 6; },
      [](GridSpec& g) { g.orientation_count = 576; },
  };
  for (const auto& change : changes) {
    GraspMap a = b;
    change(a.grid);
    try {
      compare_maps(a, b);
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("maps are on different grids: ", 0), 0u) << e.what();
    }
  }
  // Rounding noise far below the resolution is the same grid.
  GraspMap a = b;
  a.grid.origin.x() += 1e-15;
  EXPECT_NO_THROW(compare_maps(a, b));
}

TEST(Queries, CellPoseInInput) {
  GraspMap m = make_map({{72 * 123 + 5, 0.9}});
  const MapCell& c = m.cells[0];
  Eigen::Isometry3d input_from_object = Eigen::Isometry3d::Identity();
  input_from_object.linear() =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix();
  input_from_object.translation() = Eigen::Vector3d(1, 2, 3);
  m.input_from_object = input_from_object.matrix();

  const Eigen::Isometry3d ow = object_from_wrist(c);
  EXPECT_TRUE(ow.translation().isApprox(c.position));
  EXPECT_TRUE(ow.linear().isApprox(c.rotation.toRotationMatrix()));

  const Eigen::Isometry3d pose = cell_pose_in_input(m, c);
  // The wrist origin maps like a point, the approach axis like a direction.
  EXPECT_TRUE(pose.translation().isApprox(input_from_object * c.position, 1e-12));
  EXPECT_TRUE((pose.linear() * Eigen::Vector3d::UnitZ())
                  .isApprox(input_from_object.linear() * (c.rotation * Eigen::Vector3d::UnitZ()), 1e-12));
  EXPECT_TRUE(pose.matrix().row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1)));
}

}  // namespace
}  // namespace graspmap
