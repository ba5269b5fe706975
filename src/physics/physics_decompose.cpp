// The default collision model of a cloud: an approximate convex decomposition of its points and
// outward normals (convex_pieces_from_points, include/graspmap/physics.hpp; docs/validation.md,
// "The cloud's convex pieces").
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/parameter_check.hpp"
#include "geometry/convex_solid.hpp"
#include "graspmap/error.hpp"
#include "graspmap/physics.hpp"
#include "physics/physics_points.hpp"

namespace graspmap {
namespace {

using physics::KeyEq;
using physics::KeyHash;
using physics::thin_points;

/// How far each point is moved inward: `thickness`, or half the distance to where the inward ray
/// leaves the object when that is nearer (a point not facing the same way, within 2 x thickness
/// along -normal and within `lateral` of that line; the points thinned to lateral / 2 per normal
/// direction stand for the surface), so that the
/// pieces of a thin wall stay inside it and those of a thick part reach deep into it.
std::vector<double> inward_depths(const std::vector<Eigen::Vector3d>& points,
                                  const std::vector<Eigen::Vector3d>& normals, double thickness,
                                  double lateral) {
  const double reach = 2 * thickness;
  std::unordered_map<Eigen::Vector3i, std::vector<std::size_t>, KeyHash, KeyEq> grid;
  const auto key = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector3i((p / reach).array().floor().cast<int>());
  };
  // Candidates: the points thinned to lateral / 2 within each of six normal-direction groups
  // (the dominant axis and its sign), so that the two faces of a thin wall both stay.
  std::array<std::vector<std::size_t>, 6> groups;
  for (std::size_t i = 0; i < points.size(); ++i) {
    int axis = 0;
    normals[i].cwiseAbs().maxCoeff(&axis);
    groups[2 * std::size_t(axis) + (normals[i][axis] < 0 ? 1 : 0)].push_back(i);
  }
  for (const std::vector<std::size_t>& group : groups) {
    std::vector<Eigen::Vector3d> members;
    members.reserve(group.size());
    for (std::size_t i : group) members.push_back(points[i]);
    for (std::size_t m : thin_points(members, 0.5 * lateral)) grid[key(points[group[m]])].push_back(group[m]);
  }
  std::vector<double> depth(points.size(), thickness);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d in = -normals[i].normalized();
    const Eigen::Vector3i k = key(points[i]);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find(k + Eigen::Vector3i(dx, dy, dz));
          if (it == grid.end()) continue;
          for (std::size_t j : it->second) {
            // The same surface (facing the same way) does not bound the depth; every other does.
            if (normals[j].dot(in) < -0.25 * normals[j].norm()) continue;
            const Eigen::Vector3d d = points[j] - points[i];
            const double along = d.dot(in);
            if (along <= 0 || along >= 2 * depth[i] || (d - along * in).squaredNorm() > lateral * lateral)
              continue;
            depth[i] = 0.5 * along;
          }
        }
  }
  return depth;
}

/// The nearest of a set of points (hash grid, searched ring by ring).
class NearestPoint {
 public:
  NearestPoint(const std::vector<Eigen::Vector3d>& points, std::vector<std::size_t> ids, double cell)
      : points_(points), cell_(cell) {
    for (std::size_t i : ids) grid_[key(points[i])].push_back(i);
    lo_ = hi_ = key(points[ids.front()]);
    for (std::size_t i : ids) lo_ = lo_.cwiseMin(key(points[i])), hi_ = hi_.cwiseMax(key(points[i]));
  }
  std::size_t operator()(const Eigen::Vector3d& q) const {
    const Eigen::Vector3i k = key(q);
    std::size_t best = 0;
    double best_d2 = std::numeric_limits<double>::infinity();
    const int max_ring = (hi_ - lo_).cwiseAbs().maxCoeff() + (k - lo_).cwiseAbs().maxCoeff() + 1;
    for (int r = 0; r <= max_ring; ++r) {
      // Every point of ring r is at least (r - 1) cells away: stop once that exceeds the best.
      if (r > 0 && double(r - 1) * cell_ * double(r - 1) * cell_ > best_d2) break;
      for (int dx = -r; dx <= r; ++dx)
        for (int dy = -r; dy <= r; ++dy)
          for (int dz = -r; dz <= r; ++dz) {
            if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != r) continue;
            const auto it = grid_.find(k + Eigen::Vector3i(dx, dy, dz));
            if (it == grid_.end()) continue;
            for (std::size_t j : it->second)
              if (const double d2 = (points_[j] - q).squaredNorm(); d2 < best_d2) best_d2 = d2, best = j;
          }
    }
    return best;
  }

 private:
  Eigen::Vector3i key(const Eigen::Vector3d& p) const { return (p / cell_).array().floor().cast<int>(); }
  const std::vector<Eigen::Vector3d>& points_;
  double cell_;
  std::unordered_map<Eigen::Vector3i, std::vector<std::size_t>, KeyHash, KeyEq> grid_;
  Eigen::Vector3i lo_, hi_;
};

/// One piece: its points (indices), the convex hull of them and their inward copies, and how far
/// that hull reaches outside the surface.
struct Piece {
  std::vector<std::size_t> ids;
  ConvexSolid hull;
  bool solid = false;
  double outside = 0;
};

}  // namespace

ObjectGeometry convex_pieces_from_points(const std::vector<Eigen::Vector3d>& points,
                                         const std::vector<Eigen::Vector3d>& normals, double concavity,
                                         double depth, int max_pieces) {
  const char* what = "convex_pieces_from_points";
  require_parameter(concavity > 0 && std::isfinite(concavity), what, "concavity", "> 0 and finite",
                    concavity);
  require_parameter(depth > 0 && std::isfinite(depth), what, "depth", "> 0 and finite", depth);
  require_parameter(max_pieces >= 1, what, "max_pieces", ">= 1", max_pieces);
  if (points.empty()) throw Error(std::string(what) + ": no points");
  if (normals.size() != points.size())
    throw Error(std::string(what) + ": " + std::to_string(normals.size()) + " normals for " +
                std::to_string(points.size()) + " points");
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite())
      throw Error(std::string(what) + ": point " + std::to_string(i) + " is not finite");
    const double n = normals[i].norm();
    if (!(n > 0.5 && n < 2.0))
      throw Error(std::string(what) + ": normal " + std::to_string(i) + " is not a unit vector");
  }
  // Inward copies; the surface the pieces are judged against: the points thinned to `concavity`.
  constexpr double kLateral = 0.005;  // m: how near the inward ray a point must lie to end it
  const std::vector<double> inward = inward_depths(points, normals, depth, kLateral);
  std::vector<Eigen::Vector3d> copies(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) copies[i] = points[i] - inward[i] * normals[i].normalized();
  const NearestPoint nearest(points, thin_points(points, concavity), std::max(concavity, 0.01));

  const auto make_piece = [&](std::vector<std::size_t> ids) {
    Piece piece;
    piece.ids = std::move(ids);
    std::vector<Eigen::Vector3d> vertices;
    for (std::size_t i : piece.ids) vertices.push_back(points[i]), vertices.push_back(copies[i]);
    piece.solid = convex_solid(vertices, piece.hull);
    if (!piece.solid) return piece;
    // Samples of every face longer than 2 x concavity (a smaller one, between neighbouring points,
    // cannot bridge a concavity deeper than that), at most `concavity` apart: the farthest outside
    // the surface (along the nearest point's normal) is the piece's concavity.
    for (const auto& t : piece.hull.triangles) {
      const Eigen::Vector3d e1 = t[1] - t[0], e2 = t[2] - t[0];
      const double longest = std::max({e1.norm(), e2.norm(), (t[2] - t[1]).norm()});
      if (longest < 2 * concavity) continue;
      const int n = int(std::ceil(longest / concavity));
      for (int a = 0; a < n; ++a)
        for (int b = 0; a + b < n; ++b) {
          const Eigen::Vector3d q = t[0] + (e1 * (a + 1.0 / 3) + e2 * (b + 1.0 / 3)) / n;
          const std::size_t j = nearest(q);
          piece.outside = std::max(piece.outside, (q - points[j]).dot(normals[j].normalized()));
        }
    }
    return piece;
  };

  std::vector<std::size_t> all(points.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  std::vector<Piece> pieces;
  pieces.push_back(make_piece(std::move(all)));
  while (int(pieces.size()) < max_pieces) {
    // Split the piece reaching farthest outside (the first of equals), while one exceeds concavity.
    std::size_t worst = 0;
    for (std::size_t k = 1; k < pieces.size(); ++k)
      if (pieces[k].outside > pieces[worst].outside) worst = k;
    if (!(pieces[worst].outside > concavity)) break;
    const Piece& piece = pieces[worst];
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (std::size_t i : piece.ids) centroid += points[i];
    centroid /= double(piece.ids.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t i : piece.ids) cov += (points[i] - centroid) * (points[i] - centroid).transpose();
    const Eigen::Vector3d axis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(2);
    // The halves share the points within concavity / 2 of the plane, so that they overlap and
    // leave no gap between them.
    std::vector<std::size_t> below, above;
    for (std::size_t i : piece.ids) {
      const double s = (points[i] - centroid).dot(axis);
      if (s < 0.5 * concavity) below.push_back(i);
      if (s > -0.5 * concavity) above.push_back(i);
    }
    if (below.size() < 4 || above.size() < 4 || below.size() == piece.ids.size() ||
        above.size() == piece.ids.size()) {
      pieces[worst].outside = 0;  // too few points to split: keep it as it is
      continue;
    }
    pieces[worst] = make_piece(std::move(below));
    pieces.push_back(make_piece(std::move(above)));
  }

  ObjectGeometry geometry;
  double outside = 0;
  for (Piece& piece : pieces)
    if (piece.solid) {
      outside = std::max(outside, piece.outside);
      geometry.hulls.push_back(std::move(piece.hull.vertices));
    }
  if (geometry.hulls.empty())
    throw Error(std::string(what) + ": no piece has a solid hull (" + std::to_string(points.size()) +
                " points: too few, or flat)");
  geometry.source = std::to_string(geometry.hulls.size()) + " convex pieces, at most " +
                    format_parameter(outside) + " m outside the points";
  return geometry;
}

}  // namespace graspmap
