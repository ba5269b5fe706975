#pragma once
// Metrics that compare grippers fairly (docs/design.md, "Metrics"): per map, and over the maps
// of one design on an object set. None depends on the gripper's own dimensions.
#include <cstdint>
#include <limits>
#include <vector>

#include "graspmap/map.hpp"

namespace graspmap {

struct DesignMetricParams {
  double grade = 0.5;              ///< a "good" cell has grade >= this
  int k = 10;                      ///< an object is covered with >= k good cells
  int top = 100;                   ///< epsilon_top averages epsilon_l1 over this many best cells
  int approach_bands = 8;          ///< approach bins: equal-height bands of the approach axis's z ...
  int approach_sectors = 16;       ///< ... times equal sectors of its azimuth: equal solid angles
  int orientation_neighbours = 6;  ///< a cell's orientation neighbours: the nearest grid rotations
};

/// The metrics of one map.
struct MapMetrics {
  std::int64_t cells_collision_free = 0;  ///< evaluated cells where the open gripper fits
  std::int64_t cells_graspable = 0;       ///< cells the map keeps
  double graspable_share = 0;             ///< cells_graspable / cells_collision_free (0 if none)
  std::int64_t good_cells = 0;            ///< kept cells with grade >= DesignMetricParams::grade
  bool covered = false;                   ///< good_cells >= k
  double approach_coverage = 0;  ///< solid-angle share of the sphere of approach directions with a good cell
  /// Mean over good cells of the share of their grid neighbours that are good too (NaN: no good cell).
  double pose_tolerance = std::numeric_limits<double>::quiet_NaN();
  /// Mean epsilon_l1 over the `top` best kept cells (NaN: no cell, or epsilon not computed).
  double epsilon_top = std::numeric_limits<double>::quiet_NaN();
  double best_grade = 0;  ///< the best cell's grade (0: no cell)
};

/// The metrics over one design's objects (maps that failed are left out).
struct DesignAggregate {
  int objects = 0;             ///< objects with a map
  int objects_failed = 0;      ///< objects whose job failed
  double object_coverage = 0;  ///< share of `objects` that are covered (0 when none)
  /// Means over `objects` of the per-map values (NaN values left out; NaN when none is left).
  double graspable_cells = 0, graspable_share = 0, good_cells = 0, approach_coverage = 0;
  double pose_tolerance = std::numeric_limits<double>::quiet_NaN();
  double epsilon_top = std::numeric_limits<double>::quiet_NaN();
  /// The physics success (a study with `physics:`; docs/design.md): trials and successes summed
  /// over the objects; physics_success = the mean over `objects` of each object's success rate,
  /// an object whose map has no cell counting 0 (the design cannot grasp it);
  /// physics_success_tried = the mean over the objects with trials only. NaN without physics or
  /// without such objects. Objects whose trials failed (physics_failed) are left out of both.
  std::int64_t physics_trials = 0, physics_successes = 0;
  int physics_failed = 0;
  double physics_success = std::numeric_limits<double>::quiet_NaN();
  double physics_success_tried = std::numeric_limits<double>::quiet_NaN();
};

/// Throws graspmap::Error "DesignMetricParams::<field>: must be ..., got ..." for grade outside
/// [0, 1], k < 1, top < 1, bins or neighbours < 1.
void check(const DesignMetricParams& params);

/// The metrics of `map` (docs/design.md). Deterministic.
MapMetrics map_metrics(const GraspMap& map, const DesignMetricParams& params);

/// The approach bin (0 .. bands * sectors - 1) of a unit approach direction (object frame).
int approach_bin(const Eigen::Vector3d& approach, int bands, int sectors);

/// The aggregate of the metrics of one design's maps; `failed` objects counted apart.
DesignAggregate aggregate_metrics(const std::vector<MapMetrics>& maps, int failed);

}  // namespace graspmap
