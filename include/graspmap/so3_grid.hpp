#pragma once
// Deterministic near-uniform grids on SO(3): the Hopf-fibration grids of Yershova, Jain, LaValle
// and Mitchell (2010). Level l has 72 * 8^l rotations (72, 576, 4608, ...). docs/so3-grid.md
// describes the construction and the covering radius.
#include <Eigen/Geometry>
#include <vector>

namespace graspmap {

/// True if n is 72 * 8^l for some l >= 0.
bool is_valid_orientation_count(int n);

/// The grid with exactly n rotations (n = 72 * 8^l); throws graspmap::Error otherwise, listing
/// the valid counts. The order is fixed: index i always names the same rotation.
std::vector<Eigen::Quaterniond> hopf_grid(int n);

/// Covering radius (radians, geodesic angle) measured for the grid of size n: the largest angle
/// from any rotation to its nearest grid rotation (estimated by dense random sampling, seeded).
double covering_radius(const std::vector<Eigen::Quaterniond>& grid, int samples = 20000);

}  // namespace graspmap
