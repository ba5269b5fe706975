#pragma once
// The surface scan's candidate generation with its pruning switchable, for the tests that prove
// the pruning lossless (the library always prunes: surface_scan_cells in map_builder.hpp).
#include <cstdint>
#include <vector>

#include "graspmap/map_builder.hpp"

namespace graspmap::detail {

/// Which candidates the surface scan drops before evaluation (docs/map-builder.md, "Surface scan").
enum class SurfacePruning {
  None,      ///< every voxel that enough fingers reach: the reference the pruning is tested against
  Lossless,  ///< also drop the voxels whose open gripper holds a sample or meets the support
};

/// surface_scan_cells with the given pruning; `support_dropped`, when given, receives how many
/// candidates it dropped because their open gripper meets the support (the evaluator's first test:
/// build_map counts them as OutcomeCounts::collision_support).
std::vector<std::int64_t> surface_scan_cells(const CellEvaluator& evaluator, const SurfaceScanParams& params,
                                             int threads, const ProgressFn& progress, SurfacePruning pruning,
                                             std::int64_t* support_dropped = nullptr);

}  // namespace graspmap::detail
