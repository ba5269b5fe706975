#include <Eigen/Geometry>

#include <cmath>
#include <string>
#include <vector>

#include "common/parameter_check.hpp"
#include "geometry/cloud_checks.hpp"
#include "graspmap/error.hpp"
#include "graspmap/preprocess.hpp"

namespace graspmap {
namespace {

bool finite_at_least(double v, double lo) { return std::isfinite(v) && v >= lo; }

/// "<source>: N points about S mm apart ..." for a cloud of at least a million points whose
/// spacing, estimated from its bounding box's surface, is below 0.5 mm; "" otherwise.
std::string density_hint(const Cloud& cloud) {
  constexpr std::size_t kManyPoints = 1000000;
  constexpr double kFineSpacing = 0.0005;  // m: far finer than pads and the default 5 mm grid resolve
  if (cloud.points.size() < kManyPoints) return "";
  Eigen::AlignedBox3d box;
  for (const auto& p : cloud.points) box.extend(p);
  const Eigen::Vector3d s = box.sizes();
  const double area = 2 * (s.x() * s.y() + s.y() * s.z() + s.z() * s.x());
  const double spacing = std::sqrt(area / double(cloud.points.size()));
  if (!(spacing < kFineSpacing)) return "";
  return (cloud.source.empty() ? "" : cloud.source + ": ") + std::to_string(cloud.points.size()) +
         " points about " + format_parameter(std::round(spacing * 1e6) / 1e3) +
         " mm apart, far denser than a gripper's pads resolve: normal estimation and the map will take "
         "long; ObjectInputParams::downsample 0.001 keeps one point per millimetre";
}

}  // namespace

void check(const ObjectInputParams& p) {
  require_parameter(finite_at_least(p.downsample, 0), "ObjectInputParams", "downsample",
                    "finite and >= 0 (0 = keep every point)", p.downsample);
  require_parameter(finite_at_least(p.sampling.spacing, 0), "SamplingParams", "spacing",
                    "finite and >= 0 (0 = sample point_count points)", p.sampling.spacing);
  require_parameter(p.sampling.point_count >= 1, "SamplingParams", "point_count", ">= 1",
                    p.sampling.point_count);
  require_parameter(p.normals.k >= 3, "NormalParams", "k", ">= 3", p.normals.k);
  const SegmentParams& s = p.segmentation;
  require_parameter(std::isfinite(s.plane_distance) && s.plane_distance > 0, "SegmentParams",
                    "plane_distance", "finite and > 0", s.plane_distance);
  require_parameter(std::isfinite(s.cluster_distance) && s.cluster_distance > 0, "SegmentParams",
                    "cluster_distance", "finite and > 0", s.cluster_distance);
  require_parameter(s.plane_iterations >= 1, "SegmentParams", "plane_iterations", ">= 1", s.plane_iterations);
  require_parameter(s.min_cluster_points >= 1, "SegmentParams", "min_cluster_points", ">= 1",
                    s.min_cluster_points);
  if (s.pick && !s.pick->allFinite()) throw Error("SegmentParams::pick: must be finite");
  if (p.viewpoint && !p.viewpoint->allFinite()) throw Error("ObjectInputParams::viewpoint: must be finite");
  if (p.normals.viewpoint && !p.normals.viewpoint->allFinite())
    throw Error("NormalParams::viewpoint: must be finite");
}

ObjectModel prepare_object(Cloud cloud, const ObjectInputParams& params, const ProgressFn& progress,
                           const WarningFn& warning) {
  check(params);
  if (params.viewpoint) cloud.viewpoint = params.viewpoint;
  std::optional<SupportPlane> table;
  if (params.segment) cloud = segment_object(cloud, params.segmentation, &table.emplace(), progress);
  if (params.downsample > 0) cloud = downsample(cloud, params.downsample);
  ObjectParams object = params.object;
  if (cloud.normals.size() != cloud.points.size() || params.recompute_normals) {
    // A degenerate cloud is refused before the costly normals (ObjectModel checks it again and
    // keeps the warnings).
    std::vector<std::string> ignored;
    if (cloud.points.size() >= std::size_t(std::max(object.min_points, 3)))
      check_shape(cloud.points, object, true, cloud.source, ignored);
    if (const std::string hint = density_hint(cloud); !hint.empty() && warning) warning(hint);
    NormalParams normal_params = params.normals;
    if (!normal_params.viewpoint) normal_params.viewpoint = cloud.viewpoint;
    estimate_normals(cloud, normal_params, progress);
  }
  if (!object.support) object.support = choose_support(cloud, params.support, table);
  ObjectModel model(cloud, object, progress);  // its messages name cloud.source already
  if (warning)
    for (const std::string& w : model.warnings()) warning(w);
  return model;
}

}  // namespace graspmap
