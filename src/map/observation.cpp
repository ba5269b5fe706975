// The observation model of a single-view cloud (include/graspmap/observation.hpp,
// docs/observation.md): a depth buffer over gnomonic directions from the viewpoint.
#include "graspmap/observation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "graspmap/error.hpp"

namespace graspmap {
namespace {

// Directions more than 85 degrees off the axis are outside any pinhole view.
const double kMinCos = std::cos(85.0 * 3.14159265358979323846 / 180.0);
constexpr std::int64_t kMaxBins = std::int64_t(1) << 24;
constexpr int kMaxPathSamples = 1024;

bool in_view(const Eigen::Vector3d& d, double z) {
  return z > 0 && z * z > kMinCos * kMinCos * d.squaredNorm();
}

}  // namespace

ObservationModel::ObservationModel(const std::vector<Eigen::Vector3d>& points,
                                   const Eigen::Vector3d& viewpoint, double spacing, double fov_margin,
                                   const ObservationParams& params)
    : viewpoint_(viewpoint) {
  if (!viewpoint.allFinite()) throw Error("observation model: the viewpoint is not finite");
  if (points.empty()) throw Error("observation model: the cloud has no points");
  if (!(params.bin_factor > 0) || !std::isfinite(params.bin_factor))
    throw Error("observation: 'bin_factor' must be > 0, got " + std::to_string(params.bin_factor));
  if (params.dilation < 0 || params.dilation > 16)
    throw Error("observation: 'dilation' must be in 0..16, got " + std::to_string(params.dilation));
  if (params.face_points < 2 || params.face_points > 64)
    throw Error("observation: 'face_points' must be in 2..64, got " + std::to_string(params.face_points));
  for (const auto& [name, value] : {std::pair<const char*, double>{"tolerance", params.tolerance},
                                    {"path_step", params.path_step},
                                    {"fov_margin", fov_margin}})
    if (!(value >= 0) || !std::isfinite(value))
      throw Error(std::string("observation: '") + name + "' must be >= 0, got " + std::to_string(value));

  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= double(points.size());
  const Eigen::Vector3d to_centroid = centroid - viewpoint;
  if (!(to_centroid.norm() > 1e-9))
    throw Error("observation model: the viewpoint coincides with the cloud's centroid");
  axis_ = to_centroid.normalized();
  int least = 0;  // the unit axis least aligned with the view axis (lowest index on ties)
  axis_.cwiseAbs().minCoeff(&least);
  b1_ = axis_.cross(Eigen::Vector3d::Unit(least)).normalized();
  b2_ = axis_.cross(b1_);

  // Gnomonic coordinates and ranges of the points the sensor can have seen.
  struct Projected {
    double u, v, range;
  };
  std::vector<Projected> seen;
  seen.reserve(points.size());
  Eigen::Vector2d lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const auto& p : points) {
    const Eigen::Vector3d d = p - viewpoint;
    const double z = d.dot(axis_);
    if (!in_view(d, z)) continue;
    const Projected q{d.dot(b1_) / z, d.dot(b2_) / z, d.norm()};
    lo = lo.cwiseMin(Eigen::Vector2d(q.u, q.v));
    hi = hi.cwiseMax(Eigen::Vector2d(q.u, q.v));
    seen.push_back(q);
  }
  if (seen.empty()) throw Error("observation model: no point of the cloud lies in front of the viewpoint");

  std::vector<double> ranges(seen.size());
  for (std::size_t i = 0; i < seen.size(); ++i) ranges[i] = seen[i].range;
  const auto mid = ranges.begin() + std::ptrdiff_t(ranges.size() / 2);
  std::nth_element(ranges.begin(), mid, ranges.end());
  const double median_range = std::max(*mid, 1e-9);

  const double point_spacing = spacing > 0 && std::isfinite(spacing) ? spacing : 1e-3;
  tolerance_ = params.tolerance > 0 ? params.tolerance : 3 * point_spacing;
  path_step_ = params.path_step > 0 ? params.path_step : point_spacing;
  face_points_ = params.face_points;
  empty_unobserved_ = params.empty_unobserved;
  fov_margin_ = fov_margin;
  bin_ = params.bin_factor * point_spacing / median_range;
  const int dil = params.dilation;
  const auto bins_along = [&](double extent) {
    return std::max<std::int64_t>(1, std::int64_t(std::ceil(extent / bin_))) + 2 * dil;
  };
  while (double(bins_along(hi.x() - lo.x())) * double(bins_along(hi.y() - lo.y())) > double(kMaxBins))
    bin_ *= 1.5;  // a cloud too large for the buffer: coarser bins
  inv_bin_ = 1 / bin_;
  nu_ = int(bins_along(hi.x() - lo.x()));
  nv_ = int(bins_along(hi.y() - lo.y()));
  u0_ = lo.x() - dil * bin_;
  v0_ = lo.y() - dil * bin_;
  const double margin = fov_margin / median_range;
  extent_lo_ = lo.array() - margin;
  extent_hi_ = hi.array() + margin;

  // The observed ranges per bin: nearest and farthest. A surface seen obliquely spans a range
  // interval within one bin; a point is behind it only when it is behind all of it.
  const double inf = std::numeric_limits<double>::infinity();
  const std::size_t bins = std::size_t(nu_) * std::size_t(nv_);
  std::vector<double> nearest(bins, inf), farthest(bins, -inf);
  for (const Projected& q : seen) {
    const int iu = std::clamp(int(std::floor((q.u - u0_) * inv_bin_)), 0, nu_ - 1);
    const int iv = std::clamp(int(std::floor((q.v - v0_) * inv_bin_)), 0, nv_ - 1);
    const std::size_t b = std::size_t(iv) * std::size_t(nu_) + std::size_t(iu);
    nearest[b] = std::min(nearest[b], q.range);
    farthest[b] = std::max(farthest[b], q.range);
  }
  // Dilation: an empty bin takes the range interval of the filled bins around it (gaps between
  // pixels, one-pixel holes, the rim of the silhouette).
  std::vector<double> lo_range = nearest, hi_range = farthest;
  if (dil > 0)
    for (int iv = 0; iv < nv_; ++iv)
      for (int iu = 0; iu < nu_; ++iu) {
        const std::size_t b = std::size_t(iv) * std::size_t(nu_) + std::size_t(iu);
        if (std::isfinite(nearest[b])) continue;
        for (int jv = std::max(0, iv - dil); jv <= std::min(nv_ - 1, iv + dil); ++jv)
          for (int ju = std::max(0, iu - dil); ju <= std::min(nu_ - 1, iu + dil); ++ju) {
            const std::size_t n = std::size_t(jv) * std::size_t(nu_) + std::size_t(ju);
            lo_range[b] = std::min(lo_range[b], nearest[n]);
            hi_range[b] = std::max(hi_range[b], farthest[n]);
          }
      }
  near2_.resize(bins);
  far2_.resize(bins);
  for (std::size_t i = 0; i < bins; ++i) {
    if (!std::isfinite(lo_range[i])) {
      near2_[i] = far2_[i] = -1;
      continue;
    }
    const double near = std::max(0.0, lo_range[i] - tolerance_), far = hi_range[i] + tolerance_;
    near2_[i] = near * near;
    far2_[i] = far * far;
  }
}

std::size_t ObservationModel::filled_bins() const {
  return std::size_t(std::count_if(far2_.begin(), far2_.end(), [](double f) { return f >= 0; }));
}

Visibility ObservationModel::classify_view(const Eigen::Vector3d& d) const {
  const double z = d.x();
  if (!in_view(d, z)) return Visibility::OutsideView;
  const double inv_z = 1 / z;
  const double u = d.y() * inv_z, v = d.z() * inv_z;
  if (!(u >= extent_lo_.x() && u <= extent_hi_.x() && v >= extent_lo_.y() && v <= extent_hi_.y()))
    return Visibility::OutsideView;
  const double fu = std::floor((u - u0_) * inv_bin_), fv = std::floor((v - v0_) * inv_bin_);
  const Visibility empty = empty_unobserved_ ? Visibility::OutsideView : Visibility::Free;
  if (fu < 0 || fv < 0 || fu >= nu_ || fv >= nv_) return empty;  // saw past the object
  const std::size_t bin = std::size_t(fv) * std::size_t(nu_) + std::size_t(fu);
  const double far2 = far2_[bin];
  if (far2 < 0) return empty;
  const double r2 = d.squaredNorm();
  if (r2 > far2) return Visibility::Behind;
  return r2 < near2_[bin] ? Visibility::Free : Visibility::Surface;
}

Visibility ObservationModel::classify(const Eigen::Vector3d& q) const {
  return classify_view(to_view(q - viewpoint_));
}

bool ObservationModel::segment_unobserved(const Eigen::Vector3d& d0, const Eigen::Vector3d& u,
                                          double length) const {
  const int steps = length > 0 ? int(std::min<double>(kMaxPathSamples, std::ceil(length / path_step_))) : 0;
  for (int k = 0; k <= steps; ++k) {
    const double s = steps > 0 ? length * double(k) / double(steps) : 0.0;
    const Visibility vis = classify_view(d0 + s * u);
    if (vis == Visibility::Behind || vis == Visibility::OutsideView) return true;
  }
  return false;
}

std::uint8_t ObservationModel::finger_flags(const GripperModel& gripper,
                                            const Eigen::Isometry3d& object_from_wrist,
                                            const std::vector<double>& travels) const {
  std::uint8_t flags = 0;
  const Eigen::Matrix3d& R = object_from_wrist.linear();
  const Eigen::Vector3d w = R.col(2);
  const int n = face_points_;
  for (std::size_t f = 0; f < gripper.fingers.size() && f < travels.size(); ++f) {
    const std::uint8_t bit = std::uint8_t(1u << std::min<std::size_t>(f, 7));
    if (flags & bit) continue;
    const Finger& finger = gripper.fingers[f];
    const Eigen::Vector3d u_object = R * finger.closing.normalized();
    // Face and path directions in view coordinates: v = w x u (pad width), w (pad height).
    const Eigen::Vector3d u = to_view(u_object), v = to_view(w.cross(u_object)), wv = to_view(w);
    const Eigen::Vector3d d_center = to_view(object_from_wrist * finger.pad_center - viewpoint_);
    const double hw = 0.5 * finger.pad_width, hh = 0.5 * finger.pad_height;
    const double length = std::max(0.0, travels[f]);
    bool hit = false;
    for (int i = 0; i < n && !hit; ++i) {
      const double a = -hw + 2 * hw * double(i) / double(n - 1);
      for (int j = 0; j < n && !hit; ++j) {
        const double b = -hh + 2 * hh * double(j) / double(n - 1);
        hit = segment_unobserved(d_center + a * v + b * wv, u, length);
      }
    }
    if (hit) flags |= bit;
  }
  return flags;
}

}  // namespace graspmap
