#pragma once
// Step 1 of the pipeline: an object's points in memory (graspmap::core). Reading them from files
// is graspmap::io (cloud_io.hpp). All coordinates are metres.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace graspmap {

/// A raw point cloud as read from a file (input frame, metres).
struct Cloud {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;      ///< empty, or one (unit, outward) normal per point
  std::optional<Eigen::Vector3d> viewpoint;  ///< sensor origin (PCD VIEWPOINT), when known
  bool from_mesh = false;                    ///< sampled from a closed mesh (a full model)
  std::string source;                        ///< file name, for messages
};

/// A triangle mesh (input frame, metres).
struct Mesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> faces;
};

/// How meshes are turned into clouds. Exactly one of the two is used: spacing when > 0.
struct SamplingParams {
  int point_count = 5000;  ///< number of points sampled over the surface (default 5000)
  double spacing = 0.0;    ///< if > 0: sample so that neighbours are about this far apart (m)
  unsigned seed = 1;       ///< the sampler is deterministic for a seed
};

/// A cloud from raw points and optional normals (e.g. from a depth camera or numpy), cleaned as
/// the file readers clean theirs: non-finite points are dropped (with their normals); normals
/// are normalised and kept only when every kept point has a finite non-zero one. `source` names
/// the cloud in messages. Throws graspmap::Error "<source>: no finite points" when none is left.
Cloud make_cloud(std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> normals,
                 const std::string& source);

/// Samples points evenly (area-weighted, then Poisson-disk-like thinning) over the mesh surface,
/// with outward normals taken from the faces (consistently oriented away from the interior).
Cloud sample_mesh(const Mesh& mesh, const SamplingParams& params, const std::string& source);

}  // namespace graspmap
