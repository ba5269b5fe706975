#pragma once
// Cloud clean-up before the object model is built: downsampling, normals, scene segmentation,
// and prepare_object, which runs them in order and builds the object model.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "graspmap/cloud.hpp"
#include "graspmap/object_model.hpp"
#include "graspmap/progress.hpp"
#include "graspmap/support.hpp"

namespace graspmap {

/// Voxel-grid downsampling: one point per occupied cube of side `spacing` (the point nearest
/// the cube's centroid, so points stay on the surface; normals kept). Deterministic.
Cloud downsample(const Cloud& cloud, double spacing);

struct NormalParams {
  int k = 16;                                ///< neighbours used in the PCA fit (default 16)
  std::optional<Eigen::Vector3d> viewpoint;  ///< orient toward this point (single views)
};

/// Estimates unit normals by k-nearest-neighbour PCA (smallest eigenvector of the neighbourhood
/// covariance) and orients them: toward `params.viewpoint` (or cloud.viewpoint) when given,
/// else outward (away from the interior) for a full model, by propagating orientation over the
/// k-NN graph from points whose outward side is certain (extreme points along the principal axes).
/// A viewpoint inside the points' convex hull cannot be a sensor's and is ignored (outward
/// normals; ObjectModel then drops it with a warning). Replaces cloud.normals. Reports
/// ProgressStage::Normals (points fitted, then points oriented) and is cancelled
/// (graspmap::Cancelled) through `progress`;
/// the normals do not depend on it nor on the thread count. Throws graspmap::Error when there are
/// fewer than 3 points.
void estimate_normals(Cloud& cloud, const NormalParams& params, const ProgressFn& progress = {});

struct SegmentParams {
  double plane_distance = 0.005;        ///< RANSAC inlier distance of the dominant plane (m)
  int plane_iterations = 500;           ///< RANSAC iterations (seeded, deterministic)
  double cluster_distance = 0.01;       ///< Euclidean clustering neighbour distance (m)
  int min_cluster_points = 30;          ///< smaller clusters are ignored
  std::optional<Eigen::Vector3d> pick;  ///< keep the cluster nearest this point; else the largest
  unsigned seed = 1;
};

/// A scene split into its dominant plane and the clusters of the points off it.
struct SceneSegments {
  /// The RANSAC plane (unit normal; its sign is as fitted, not toward any cluster).
  SupportPlane plane;
  std::vector<int> plane_points;  ///< the scene's points within plane_distance of it, ascending
  /// Every Euclidean cluster of at least min_cluster_points points off the plane: scene point
  /// indices, ascending; clusters in the order of their lowest-index point.
  std::vector<std::vector<int>> clusters;
  std::size_t clusters_found = 0;  ///< clusters of any size (the small ones are not listed)
};

/// The dominant plane (RANSAC, seeded) and every cluster off it (Euclidean clustering). Throws
/// graspmap::Error for fewer than 3 points, a non-finite point or non-positive distances.
SceneSegments segment_scene(const Cloud& scene, const SegmentParams& params, const ProgressFn& progress = {});

/// The points (and normals, when every point has one) of `cloud` at `ids`, in that order; the
/// viewpoint, source and mesh flag are kept.
Cloud subset(const Cloud& cloud, const std::vector<int>& ids);

/// Scene segmentation: removes the dominant plane (RANSAC) and clusters the rest (Euclidean
/// clustering), returning the chosen cluster (viewpoint and normals kept). When `table` is given,
/// it receives the removed plane with its normal toward the chosen cluster (the support).
/// Reports ProgressStage::Segmentation (RANSAC iterations), then ProgressStage::Clustering (points
/// off the plane labelled) to `progress`, and throws graspmap::Cancelled when it returns false; the
/// result does not depend on it. Throws graspmap::Error when nothing is left.
Cloud segment_object(const Cloud& scene, const SegmentParams& params, SupportPlane* table = nullptr,
                     const ProgressFn& progress = {});

struct ObjectInputParams {
  SamplingParams sampling;  ///< for meshes
  double downsample = 0;    ///< voxel spacing (m); 0 = keep every point
  bool segment = false;     ///< remove the dominant plane, keep one cluster
  SegmentParams segmentation;
  /// The plane the object rests on (choose_support, given the segmented table); ignored when
  /// object.support is set already.
  SupportParams support;
  std::optional<Eigen::Vector3d> viewpoint;  ///< overrides the file's VIEWPOINT
  bool recompute_normals = false;            ///< ignore the file's normals
  NormalParams normals;
  ObjectParams object;
};

/// Throws graspmap::Error naming the field ("ObjectInputParams::downsample: must be ...") unless
/// every numeric field is finite and in range: downsample and sampling.spacing >= 0,
/// sampling.point_count >= 1, normals.k >= 3, the segmentation's distances > 0 and counts >= 1,
/// the viewpoint and pick point finite.
void check(const ObjectInputParams& params);

/// The cloud -> object-model part of the pipeline, in this order: parameter check (check()),
/// viewpoint override, segmentation, downsampling, shape checks (ObjectParams), normals (estimated
/// when missing or when recompute_normals), support
/// (choose_support), ObjectModel. `warning` receives each of the model's warnings and, before the
/// normals are estimated, a hint to downsample a cloud of a million points or more whose points
/// are on average closer than 0.5 mm (far finer than a gripper's pads resolve). `progress`
/// receives the segmentation's and the normals' stages and cancels them. Throws graspmap::Error,
/// prefixed with cloud.source when it is set.
ObjectModel prepare_object(Cloud cloud, const ObjectInputParams& params, const ProgressFn& progress = {},
                           const WarningFn& warning = {});

}  // namespace graspmap
