#pragma once
// Deterministic near-uniform grids on SO(3): the Hopf-fibration grids of Yershova, Jain, LaValle
// and Mitchell (2010). Level l has 72 * 8^l rotations (72, 576, 4608, ...); the "aligned" grid of
// a level adds the axis-aligned rotations (wrist axes along the object frame's axes) that the
// Hopf grid lacks (88, 600, 4632, ...). docs/so3-grid.md describes the construction and the
// covering radius.
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace graspmap {

/// True if n is the size of a Hopf grid (72 * 8^l) or of an aligned grid (Hopf + axes).
bool is_valid_orientation_count(int n);

/// The valid sizes as text, for error messages: "72 (+ axes: 88), 576 (+ axes: 600), ...".
std::string valid_orientation_counts();

/// The map's orientations: hopf_grid(n) when n = 72 * 8^l; for n = 72 * 8^l + k (the aligned
/// grid), that Hopf grid followed by the k rotations of axis_aligned_rotations() it does not
/// contain, in that order. Throws graspmap::Error for other n, listing the valid sizes. The order
/// is fixed: index i always names the same rotation.
std::vector<Eigen::Quaterniond> orientation_grid(int n);

/// The Hopf grid with exactly n = 72 * 8^l rotations; throws graspmap::Error otherwise.
std::vector<Eigen::Quaterniond> hopf_grid(int n);

/// The 24 rotations whose columns (wrist x, y, z) are signed coordinate axes: approach (z) along
/// +z, -z, +x, -x, +y, -y, and for each the closing axis (x) along the other axes in the order
/// +x, -x, +y, -y, +z, -z. Quaternions have w >= 0 (w = 0: first non-zero component > 0).
std::vector<Eigen::Quaterniond> axis_aligned_rotations();

/// The geodesic angle (radians, [0, pi]) between the rotations of two unit quaternions:
/// 2 acos |a . b|.
double rotation_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);
/// The same angle between two rotation matrices: acos((trace(a^T b) - 1) / 2).
double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

/// The angular spacing of orientation_grid(n): the fibre step of its Hopf level, pi / (3 * 2^l)
/// (60 degrees for 72 and 88 rotations, 30 for 576 and 600, ...). Throws for an invalid n.
double orientation_spacing(int orientation_count);

/// Two rotations of orientation_grid(n) are neighbours when their geodesic angle is at most this:
/// 1.5 x orientation_spacing(n) (8 to 18 neighbours each; docs/planning.md, pose regions).
double orientation_neighbour_angle(int orientation_count);

/// For each rotation of orientation_grid(n), its neighbours (within orientation_neighbour_angle)'s
/// indices, ascending.
std::vector<std::vector<int>> orientation_neighbours(int orientation_count);

/// For each rotation of orientation_grid(n), the indices of its `count` nearest others
/// (geodesic angle; ties by index), nearest first (docs/design.md, pose tolerance).
std::vector<std::vector<int>> nearest_orientations(int orientation_count, int count);

/// Covering radius (radians, geodesic angle) measured for the grid of size n: the largest angle
/// from any rotation to its nearest grid rotation (estimated by dense random sampling, seeded).
double covering_radius(const std::vector<Eigen::Quaterniond>& grid, int samples = 20000);

}  // namespace graspmap
