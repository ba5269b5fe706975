// Hopf-fibration grids on SO(3) (Yershova, Jain, LaValle, Mitchell 2010). See docs/so3-grid.md.
//
// Level l: the base S^2 grid is HEALPix with Nside = 2^l (12 * 4^l pixel centres, RING order),
// the fibre S^1 grid has m = 6 * 2^l angles psi_k = (k + 1/2) * 2 pi / m. Rotation index
// i = pixel * m + k. The rotation of (theta, phi, psi) is
//     R = Rz(phi) * Ry(theta) * Rz(psi - phi),
// so the rotated z axis (the wrist's approach axis) is the pixel centre direction (theta, phi)
// and psi turns the rotation about that axis. As a quaternion (w, x, y, z):
//     w = cos(theta/2) cos(psi/2)          x = sin(theta/2) sin(psi/2 - phi)
//     y = sin(theta/2) cos(psi/2 - phi)    z = cos(theta/2) sin(psi/2)
// which is the paper's Hopf coordinates (x1, x2, x3, x4) of (theta, -phi, psi) taken in the
// order (x1, x4, x3, x2): a permutation of coordinates and a reflection of the sphere, both
// isometries, so the grid keeps the paper's uniformity. Quaternions are stored with w >= 0.
#include "graspmap/so3_grid.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "graspmap/error.hpp"

namespace graspmap {
namespace {

struct Direction {
  double theta;  // polar angle from +z, [0, pi]
  double phi;    // azimuth, [0, 2 pi)
};

/// HEALPix pixel centres in RING order (Gorski et al. 2005): rings i = 1 .. 4 Nside - 1 from the
/// north pole, pixels j within a ring by increasing phi.
std::vector<Direction> healpix_ring_centres(int nside) {
  const double pi = std::numbers::pi;
  const double n = nside;
  std::vector<Direction> out;
  out.reserve(std::size_t(12) * nside * nside);
  for (int i = 1; i <= 4 * nside - 1; ++i) {
    if (i < nside || i > 3 * nside) {
      // Polar caps: ring i (or its mirror 4 Nside - i) has 4 i' pixels.
      const int ip = i < nside ? i : 4 * nside - i;
      double z = 1.0 - double(ip) * ip / (3.0 * n * n);
      if (i > 3 * nside) z = -z;
      const double theta = std::acos(z);
      for (int j = 1; j <= 4 * ip; ++j) out.push_back({theta, (j - 0.5) * pi / (2.0 * ip)});
    } else {
      // Equatorial belt: 4 Nside pixels per ring, alternate rings shifted by half a pixel.
      const double z = 4.0 / 3.0 - 2.0 * i / (3.0 * n);
      const double theta = std::acos(z);
      const int s = (i - nside + 1) % 2;
      for (int j = 1; j <= 4 * nside; ++j) out.push_back({theta, (j - 0.5 * s) * pi / (2.0 * n)});
    }
  }
  return out;
}

int level_of(int n) {
  if (n < 72 || n % 72 != 0) return -1;
  int r = n / 72, level = 0;
  while (r % 8 == 0) {
    r /= 8;
    ++level;
  }
  return r == 1 ? level : -1;
}

bool same_rotation(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return std::abs(std::abs(a.dot(b)) - 1.0) < 1e-12;
}

/// w >= 0, and for w = 0 the first non-zero of (x, y, z) > 0: one of q, -q, the same on every
/// platform.
Eigen::Quaterniond canonical(Eigen::Quaterniond q) {
  q.normalize();
  const double c[4] = {q.w(), q.x(), q.y(), q.z()};
  for (double v : c) {
    if (std::abs(v) < 1e-12) continue;
    if (v < 0) q.coeffs() = -q.coeffs();
    break;
  }
  return q;
}

/// The axis-aligned rotations missing from the Hopf grid of a level, in axis_aligned_rotations()
/// order.
std::vector<Eigen::Quaterniond> aligned_extras(const std::vector<Eigen::Quaterniond>& hopf) {
  std::vector<Eigen::Quaterniond> extras;
  for (const Eigen::Quaterniond& a : axis_aligned_rotations()) {
    bool present = false;
    for (const Eigen::Quaterniond& h : hopf) present = present || same_rotation(a, h);
    if (!present) extras.push_back(a);
  }
  return extras;
}

/// Number of axis-aligned rotations the Hopf grid of `level` lacks (computed once per level).
int extra_count(int level) {
  static const int counts[] = {int(aligned_extras(hopf_grid(72)).size()),
                               int(aligned_extras(hopf_grid(576)).size())};
  // From level 1 on the equatorial HEALPix ring is shifted by half a pixel and no pixel is a
  // pole, so no Hopf rotation has its approach axis along a coordinate axis (tested).
  return counts[std::min(level, 1)];
}

/// Level of a grid size: Hopf grid (aligned = false) or Hopf grid plus the axis-aligned rotations
/// it lacks (aligned = true); -1 if n is neither.
int level_of_size(int n, bool& aligned) {
  aligned = false;
  if (const int l = level_of(n); l >= 0) return l;
  for (std::int64_t base = 72, l = 0; base < n; base *= 8, ++l)
    if (base + extra_count(int(l)) == n) {
      aligned = true;
      return int(l);
    }
  return -1;
}

std::string valid_counts_text() {
  std::string s;
  for (std::int64_t n = 72, l = 0; l < 5; n *= 8, ++l) {
    if (!s.empty()) s += ", ";
    s += std::to_string(n) + " (+ axes: " + std::to_string(n + extra_count(int(l))) + ")";
  }
  return s + ", ...";
}

/// 53 random bits as a double in [0, 1): portable across standard libraries.
double uniform01(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

}  // namespace

bool is_valid_orientation_count(int n) {
  bool aligned = false;
  return level_of_size(n, aligned) >= 0;
}

std::string valid_orientation_counts() { return valid_counts_text(); }

std::vector<Eigen::Quaterniond> axis_aligned_rotations() {
  // Approach (wrist z) along +z, -z, +x, -x, +y, -y; for each, the closing axis (wrist x) along
  // the remaining signed axes in the order +x, -x, +y, -y, +z, -z; wrist y = z x x.
  std::vector<Eigen::Quaterniond> out;
  out.reserve(24);
  const Eigen::Vector3d axes[6] = {Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(),
                                   Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitY(),
                                   Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()};
  const int approach_order[6] = {4, 5, 0, 1, 2, 3};
  for (int a : approach_order) {
    for (int c = 0; c < 6; ++c) {
      if (c / 2 == a / 2) continue;
      Eigen::Matrix3d r;
      r.col(0) = axes[c];
      r.col(2) = axes[a];
      r.col(1) = axes[a].cross(axes[c]);
      out.push_back(canonical(Eigen::Quaterniond(r)));
    }
  }
  return out;
}

std::vector<Eigen::Quaterniond> orientation_grid(int n) {
  bool aligned = false;
  const int level = level_of_size(n, aligned);
  if (level < 0)
    throw Error("orientation count must be 72 * 8^l, or that plus the axis-aligned rotations (one of " +
                valid_counts_text() + "), got " + std::to_string(n));
  std::vector<Eigen::Quaterniond> grid = hopf_grid(72 << (3 * level));
  if (aligned) {
    const std::vector<Eigen::Quaterniond> extras = aligned_extras(grid);
    grid.insert(grid.end(), extras.begin(), extras.end());
  }
  return grid;
}

std::vector<Eigen::Quaterniond> hopf_grid(int n) {
  const int level = level_of(n);
  if (level < 0) throw Error("Hopf grid size must be 72 * 8^l, got " + std::to_string(n));
  const int nside = 1 << level;
  const int m = 6 << level;
  const std::vector<Direction> pixels = healpix_ring_centres(nside);
  std::vector<Eigen::Quaterniond> grid;
  grid.reserve(std::size_t(n));
  const double pi = std::numbers::pi;
  for (const Direction& d : pixels) {
    const double ct = std::cos(d.theta / 2), st = std::sin(d.theta / 2);
    for (int k = 0; k < m; ++k) {
      const double psi = (k + 0.5) * 2.0 * pi / m;
      Eigen::Quaterniond q(ct * std::cos(psi / 2), st * std::sin(psi / 2 - d.phi),
                           st * std::cos(psi / 2 - d.phi), ct * std::sin(psi / 2));
      q.normalize();
      if (q.w() < 0) q.coeffs() = -q.coeffs();
      grid.push_back(q);
    }
  }
  return grid;
}

double covering_radius(const std::vector<Eigen::Quaterniond>& grid, int samples) {
  if (grid.empty()) throw Error("covering_radius: empty grid");
  if (samples <= 0) throw Error("covering_radius: samples must be > 0, got " + std::to_string(samples));
  std::mt19937_64 rng(0x5eed2010u);
  const double two_pi = 2.0 * std::numbers::pi;
  double worst_dot = 1.0;  // smallest (over samples) of the largest |q . g| over the grid
  for (int s = 0; s < samples; ++s) {
    // Shoemake (1992): uniform random unit quaternion.
    const double u1 = uniform01(rng), u2 = uniform01(rng), u3 = uniform01(rng);
    const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
    const double qx = a * std::sin(two_pi * u2), qy = a * std::cos(two_pi * u2);
    const double qz = b * std::sin(two_pi * u3), qw = b * std::cos(two_pi * u3);
    double best = 0;
    for (const Eigen::Quaterniond& g : grid) {
      const double d = std::abs(qw * g.w() + qx * g.x() + qy * g.y() + qz * g.z());
      if (d > best) best = d;
    }
    if (best < worst_dot) worst_dot = best;
  }
  return 2.0 * std::acos(std::min(1.0, worst_dot));
}

}  // namespace graspmap
