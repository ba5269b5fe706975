// sample_mesh: area-weighted random candidates, thinned by weighted sample elimination
// (C. Yuksel, "Sample Elimination for Generating Poisson Disk Sample Sets", 2015), so that
// the kept points cover the surface evenly. Normals come from the (outward-oriented) faces.
#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "common/messages.hpp"
#include "geometry/point_index.hpp"
#include "graspmap/cloud.hpp"

namespace graspmap {
namespace {

constexpr double kMaxPoints = 5e6;
constexpr int kCandidatesPerPoint = 5;
// Median nearest-neighbour distance of an eliminated sample set, relative to the spacing of a
// hexagonal packing of as many points (measured: about 0.72). Used to honour `spacing`.
constexpr double kMedianToHexSpacing = 0.72;

/// Max-heap over item weights that supports lowering an item's weight.
class WeightHeap {
 public:
  explicit WeightHeap(const std::vector<double>& w) : w_(w), heap_(w.size()), pos_(w.size()) {
    for (std::size_t i = 0; i < heap_.size(); ++i) heap_[i] = pos_[i] = int(i);
    for (std::size_t i = heap_.size() / 2; i-- > 0;) down(i);
  }
  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }
  int pop() {
    const int top = heap_[0];
    move_to(0, heap_.back());
    heap_.pop_back();
    pos_[std::size_t(top)] = -1;
    if (!heap_.empty()) down(0);
    return top;
  }
  bool contains(int id) const { return pos_[std::size_t(id)] >= 0; }
  void lower(int id, double w) {
    w_[std::size_t(id)] = w;
    down(std::size_t(pos_[std::size_t(id)]));
  }

 private:
  bool above(int a, int b) const {  // a belongs nearer the top than b
    const double wa = w_[std::size_t(a)], wb = w_[std::size_t(b)];
    return wa > wb || (wa == wb && a < b);
  }
  void move_to(std::size_t slot, int id) {
    heap_[slot] = id;
    pos_[std::size_t(id)] = int(slot);
  }
  void down(std::size_t i) {
    const int id = heap_[i];
    for (;;) {
      std::size_t best = i;
      int best_id = id;
      for (std::size_t c = 2 * i + 1; c <= 2 * i + 2 && c < heap_.size(); ++c)
        if (above(heap_[c], best_id)) best = c, best_id = heap_[c];
      if (best == i) break;
      move_to(i, best_id);
      i = best;
    }
    move_to(i, id);
  }
  std::vector<double> w_;
  std::vector<int> heap_, pos_;
};

double uniform01(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

}  // namespace

Cloud sample_mesh(const Mesh& mesh, const SamplingParams& params, const std::string& source) {
  if (mesh.faces.empty()) detail::fail(source, "mesh has no faces");
  if (!(params.spacing >= 0) || !std::isfinite(params.spacing))
    detail::fail(source, "sampling spacing must be a non-negative number");
  if (params.spacing == 0 && params.point_count <= 0)
    detail::fail(source, "sampling point count must be positive, got " + std::to_string(params.point_count));
  const auto& V = mesh.vertices;
  for (const Eigen::Vector3i& f : mesh.faces)
    for (int k = 0; k < 3; ++k)
      if (f[k] < 0 || f[k] >= int(V.size()))
        detail::fail(source, "face vertex index " + std::to_string(f[k]) + " out of range (" +
                                 std::to_string(V.size()) + " vertices)");

  // Orientation: a closed mesh with outward faces has positive signed volume.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& v : V) centre += v;
  centre /= double(std::max<std::size_t>(V.size(), 1));
  double volume6 = 0;
  std::vector<double> cumulative(mesh.faces.size());
  std::vector<Eigen::Vector3d> face_normal(mesh.faces.size());
  double area = 0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Eigen::Vector3d a = V[std::size_t(mesh.faces[f][0])] - centre;
    const Eigen::Vector3d b = V[std::size_t(mesh.faces[f][1])] - centre;
    const Eigen::Vector3d c = V[std::size_t(mesh.faces[f][2])] - centre;
    volume6 += a.dot(b.cross(c));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double len = n.norm();
    area += 0.5 * len;
    cumulative[f] = area;
    face_normal[f] = len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::UnitZ();
  }
  if (!(area > 0) || !std::isfinite(area)) detail::fail(source, "mesh has no surface area");
  if (volume6 < 0)
    for (auto& n : face_normal) n = -n;

  double wanted = params.point_count;
  if (params.spacing > 0) {
    const double hex = params.spacing / kMedianToHexSpacing;  // so the median neighbour is `spacing`
    wanted = std::ceil(area / (std::sqrt(3.0) / 2 * hex * hex));
  }
  if (wanted > kMaxPoints)
    detail::fail(source, "sampling would need " + std::to_string((long long)std::min(wanted, 1e18)) +
                             " points (at most " + std::to_string((long long)kMaxPoints) +
                             "): spacing too small for the surface area");
  const std::size_t n_out = std::size_t(std::max(wanted, 1.0));
  const std::size_t n_cand = n_out * kCandidatesPerPoint;

  // Area-weighted uniform candidates.
  std::mt19937_64 rng(params.seed);
  std::vector<Eigen::Vector3d> cand(n_cand);
  std::vector<std::size_t> cand_face(n_cand);
  for (std::size_t i = 0; i < n_cand; ++i) {
    const double u = uniform01(rng) * area;
    const std::size_t f = std::min<std::size_t>(
        std::size_t(std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin()),
        cumulative.size() - 1);
    const double s = std::sqrt(uniform01(rng)), t = uniform01(rng);
    const auto& F = mesh.faces[f];
    cand[i] =
        (1 - s) * V[std::size_t(F[0])] + s * (1 - t) * V[std::size_t(F[1])] + s * t * V[std::size_t(F[2])];
    cand_face[i] = f;
  }

  // Weighted sample elimination down to n_out points.
  const double r_max = std::sqrt(area / (2 * std::sqrt(3.0) * double(n_out)));
  const double r_min = r_max * 0.65 * (1 - std::pow(double(n_out) / double(n_cand), 1.5));
  const double reach = 2 * r_max;
  const auto weight = [&](std::size_t i, std::size_t j) {
    const double d = std::max((cand[i] - cand[j]).norm(), r_min);
    return std::pow(1 - d / reach, 8);
  };
  const PointIndex index(cand);
  std::vector<int> near;
  PointIndex::Matches matches;
  std::vector<double> w(n_cand, 0.0);
  for (std::size_t i = 0; i < n_cand; ++i) {
    index.radius_search(cand[i], reach, near, matches);
    for (int j : near)
      if (std::size_t(j) != i) w[i] += weight(i, std::size_t(j));
  }
  WeightHeap heap(w);
  while (heap.size() > n_out) {
    const int gone = heap.pop();
    index.radius_search(cand[std::size_t(gone)], reach, near, matches);
    for (int j : near)
      if (heap.contains(j)) {
        w[std::size_t(j)] -= weight(std::size_t(gone), std::size_t(j));
        heap.lower(j, w[std::size_t(j)]);
      }
  }

  Cloud cloud;
  cloud.points.reserve(n_out);
  cloud.normals.reserve(n_out);
  for (std::size_t i = 0; i < n_cand; ++i)
    if (heap.contains(int(i))) {
      cloud.points.push_back(cand[i]);
      cloud.normals.push_back(face_normal[cand_face[i]]);
    }
  cloud.from_mesh = true;
  cloud.source = source;
  return cloud;
}

}  // namespace graspmap
