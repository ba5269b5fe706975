#pragma once
// Queries on a graspability map (pure functions; nothing is recomputed): the best cells, a
// summary for printing, the comparison of two maps on the same grid, and cell poses.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "graspmap/map.hpp"

namespace graspmap {

/// The k cells of highest grade, best first; ties (equal grades) by ascending cell_id. NaN grades
/// rank last. k <= 0 gives none, k larger than the map gives every cell. The pointers point
/// into map.cells.
std::vector<const MapCell*> best_cells(const GraspMap& map, int k);

/// Which cells best_cells considers.
struct CellFilter {
  /// Skip cells with any unobserved bit (a finger closing through space the sensor did not see,
  /// docs/observation.md). No effect on maps whose flags were not computed (all 0).
  bool observed_only = false;
};

/// best_cells over the cells that pass `filter`.
std::vector<const MapCell*> best_cells(const GraspMap& map, int k, const CellFilter& filter);

/// The cell with this id, or nullptr (binary search: map.cells sorted by cell_id).
const MapCell* find_cell(const GraspMap& map, std::int64_t cell_id);

struct MapSummary {
  MapCounts counts;
  std::int64_t cells = 0;  ///< cells stored in the map (map.cells.size())
  /// Cells with any unobserved bit (0 when the flags were not computed: see map.observation).
  std::int64_t cells_unobserved = 0;
  /// Grade histogram: bin i counts grades in [i/10, (i+1)/10), the last bin also holds 1.0.
  /// Grades outside [0,1] fall in the nearest end bin; NaN grades are not counted.
  std::array<std::int64_t, 10> grade_histogram{};
  double grade_min = 0, grade_max = 0, grade_mean = 0;  ///< over non-NaN grades; 0 when none
  std::vector<MapCell> top_cells;                       ///< best_cells(map, top_k), copied
  std::map<std::string, double> timings;                ///< seconds, by stage (copied from the map)
};

MapSummary summarize(const GraspMap& map, int top_k);

/// A against B, where B is the reference (e.g. the exhaustive map) and A the candidate.
struct MapComparison {
  bool same_grid = false;        ///< always true when returned (different grids throw)
  std::int64_t b_graspable = 0;  ///< cells in B
  std::int64_t a_graspable = 0;  ///< cells in A
  std::int64_t shared = 0;       ///< cell ids in both
  /// shared / b_graspable. The three recalls are NaN (undefined: 0 / 0) when B has no cells.
  double recall = 1;
  /// sum of B's grades over shared cells / sum of B's grades over all B cells (equals recall when
  /// B's grades sum to 0; NaN when B is empty).
  double weighted_recall = 1;
  /// Fraction of B's top ceil(10%) cells (best_cells order, at least 1) present in A (NaN when B
  /// is empty).
  double top10_recall = 1;
  /// Every shared cell has bit-identical measures, position, quaternion, finger_support and
  /// finger_travel in A and B.
  bool shared_identical = true;
  std::int64_t shared_different = 0;  ///< shared cells that differ in any of those values
};

/// Compares two maps cell by cell. Throws graspmap::Error("maps are on different grids: ...")
/// when origin, resolution, dims or orientation_count differ (origin and resolution to within
/// 1e-9 of the resolution).
MapComparison compare_maps(const GraspMap& a, const GraspMap& b);

/// The cell's wrist pose in the object frame (position, rotation).
Eigen::Isometry3d object_from_wrist(const MapCell& cell);

/// The cell's wrist pose in the input file's frame: input_from_object * object_from_wrist.
Eigen::Isometry3d cell_pose_in_input(const GraspMap& map, const MapCell& cell);

}  // namespace graspmap
