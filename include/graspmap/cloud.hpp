#pragma once
// Step 1 of the pipeline: reading an object's points.
// Point clouds: PCD (ascii, binary, binary_compressed; organised with NaNs), PLY (ascii and
// binary little/big endian; optional normals and colours), XYZ/TXT ("x y z [nx ny nz]" per line).
// Meshes: OBJ, STL (ascii and binary), PLY with faces, OFF — sampled evenly over their surface.
// All coordinates are metres.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace graspmap {

/// A raw point cloud as read from a file (input frame, metres).
struct Cloud {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;        ///< empty, or one (unit, outward) normal per point
  std::optional<Eigen::Vector3d> viewpoint;    ///< sensor origin (PCD VIEWPOINT), when known
  bool from_mesh = false;                      ///< sampled from a closed mesh (a full model)
  std::string source;                          ///< file name, for messages
};

/// A triangle mesh (input frame, metres).
struct Mesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> faces;
};

/// How meshes are turned into clouds. Exactly one of the two is used: spacing when > 0.
struct SamplingParams {
  int point_count = 5000;   ///< number of points sampled over the surface (default 5000)
  double spacing = 0.0;     ///< if > 0: sample so that neighbours are about this far apart (m)
  unsigned seed = 1;        ///< the sampler is deterministic for a seed
};

/// True if the file extension names a mesh format (.obj, .stl, .off) or a .ply that has faces.
bool is_mesh_file(const std::string& path);

/// Reads a point cloud file (.pcd, .ply, .xyz, .txt, .pts). Non-finite points are dropped
/// (with their normals). Throws graspmap::Error naming the file and the problem
/// (unreadable, truncated, malformed header, unknown format, no points).
Cloud read_cloud(const std::string& path);

/// Reads a mesh (.obj, .stl, .off, .ply with faces). Throws graspmap::Error (no faces, bad index…).
Mesh read_mesh(const std::string& path);

/// Samples points evenly (area-weighted, then Poisson-disk-like thinning) over the mesh surface,
/// with outward normals taken from the faces (consistently oriented away from the interior).
Cloud sample_mesh(const Mesh& mesh, const SamplingParams& params, const std::string& source);

/// Reads either kind of file: meshes are sampled with `params`, clouds are read as they are.
Cloud read_object_file(const std::string& path, const SamplingParams& params);

}  // namespace graspmap
