#pragma once
// Cloud and mesh files (graspmap::io). Point clouds: PCD (ascii, binary, binary_compressed;
// organised with NaNs), PLY (ascii and binary little/big endian; optional normals and colours),
// XYZ/TXT/PTS ("x y z [nx ny nz]" per line). Meshes: OBJ, STL (ascii and binary), PLY with
// faces, OFF — sampled evenly over their surface. All coordinates are metres.
#include <string>

#include "graspmap/cloud.hpp"
#include "graspmap/progress.hpp"

namespace graspmap {

/// True if the file extension names a mesh format (.obj, .stl, .off) or a .ply that has faces.
bool is_mesh_file(const std::string& path);

/// Reads a point cloud file (.pcd, .ply, .xyz, .txt, .pts). Non-finite points are dropped
/// (with their normals). Throws graspmap::Error naming the file and the problem
/// (unreadable, truncated, malformed header, unknown format, no points). Reports
/// ProgressStage::Reading (bytes parsed) to `progress`; graspmap::Cancelled when it returns false.
Cloud read_cloud(const std::string& path, const ProgressFn& progress = {});

/// Reads a mesh (.obj, .stl, .off, .ply with faces). Throws graspmap::Error (no faces, bad index…).
/// Reports ProgressStage::Reading as read_cloud does.
Mesh read_mesh(const std::string& path, const ProgressFn& progress = {});

/// Reads either kind of file: meshes are sampled with `params`, clouds are read as they are.
Cloud read_object_file(const std::string& path, const SamplingParams& params,
                       const ProgressFn& progress = {});

/// How write_pcd writes.
struct PcdWriteOptions {
  bool binary = true;   ///< DATA binary (else ascii); either way FIELDS are float32
  bool normals = true;  ///< write normal_x normal_y normal_z when the cloud has normals
};

/// Writes a PCD file (VERSION 0.7, FIELDS x y z [normal_x normal_y normal_z], SIZE 4, TYPE F),
/// WIDTH = width, HEIGHT = height (organised when height > 1; NaN points are written as they
/// are), VIEWPOINT tx ty tz 1 0 0 0 from cloud.viewpoint (0 0 0 1 0 0 0 when unknown). The file
/// is replaced atomically. Throws graspmap::Error "<path>: ..." when width * height differs from
/// the point count, the normals do not match the points, or the file cannot be written.
void write_pcd(const Cloud& cloud, int width, int height, const std::string& path,
               const PcdWriteOptions& options = {});
/// An unorganised cloud: WIDTH = point count, HEIGHT = 1.
void write_pcd(const Cloud& cloud, const std::string& path, const PcdWriteOptions& options = {});
}  // namespace graspmap
