#pragma once
// A plausible graspable cell of a map's grid (grade and measures 0.5, two fingers), for tests and
// the map fuzz target, which cannot include the GoogleTest helpers.
#include <cstdint>
#include <vector>

#include "graspmap/map.hpp"

namespace graspmap::test {

inline MapCell plausible_cell(const GridSpec& grid, const std::vector<Eigen::Quaterniond>& rotations,
                              std::int64_t id) {
  MapCell c;
  c.cell_id = id;
  c.position = grid.voxel_center(id / grid.orientation_count);
  c.rotation = rotations[std::size_t(id % grid.orientation_count)];
  c.measures.fill(0.5);
  c.finger_support = {10, 12};
  c.finger_travel = {0.01f, 0.02f};
  return c;
}

}  // namespace graspmap::test
