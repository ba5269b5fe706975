// read_cloud / read_mesh / read_object_file: dispatch on the file extension.
#include "graspmap/cloud.hpp"
#include "graspmap/cloud_io.hpp"
#include "io/file_formats.hpp"
#include "io/io_util.hpp"

namespace graspmap {
namespace {

const char* kAllFormats = "(expected .pcd, .ply, .xyz, .txt, .pts, .obj, .stl, .off)";

bool is_cloud_extension(const std::string& ext) {
  return ext == ".pcd" || ext == ".ply" || ext == ".xyz" || ext == ".txt" || ext == ".pts";
}
bool is_mesh_extension(const std::string& ext) {
  return ext == ".obj" || ext == ".stl" || ext == ".off" || ext == ".ply";
}

[[noreturn]] void unknown_format(const std::string& path, const std::string& ext) {
  io::fail(path, ext.empty() ? std::string("no file extension to tell the format ") + kAllFormats
                             : "unknown file format " + io::quote(ext) + " " + kAllFormats);
}

/// Checks what every mesh reader must deliver: faces, valid indices, finite vertices.
void check_mesh(const Mesh& mesh, const std::string& path) {
  if (mesh.faces.empty())
    io::fail(path, "mesh has no faces (" + std::to_string(mesh.vertices.size()) + " vertices)");
  const int nv = int(mesh.vertices.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.faces[f][k] < 0 || mesh.faces[f][k] >= nv)
        io::fail(path, "face " + std::to_string(f) + ": vertex index " + std::to_string(mesh.faces[f][k]) +
                           " out of range (" + std::to_string(nv) + " vertices)");
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
    if (!mesh.vertices[v].allFinite()) io::fail(path, "vertex " + std::to_string(v) + " is not finite");
}

}  // namespace

bool is_mesh_file(const std::string& path) {
  const std::string ext = io::extension_of(path);
  if (ext == ".ply") return io::ply_has_faces(path);
  return ext == ".obj" || ext == ".stl" || ext == ".off";
}

Cloud read_cloud(const std::string& path, const ProgressFn& progress) {
  const std::string ext = io::extension_of(path);
  if (ext == ".pcd") return io::read_pcd(path, progress);
  if (ext == ".ply") return io::read_ply_cloud(path, progress);
  if (ext == ".xyz" || ext == ".txt" || ext == ".pts") return io::read_text_cloud(path, progress);
  if (is_mesh_extension(ext))
    io::fail(path, "is a mesh (" + ext + "), not a point cloud: read it with read_mesh");
  unknown_format(path, ext);
}

Mesh read_mesh(const std::string& path, const ProgressFn& progress) {
  const std::string ext = io::extension_of(path);
  Mesh mesh;
  if (ext == ".obj")
    mesh = io::read_obj(path, progress);
  else if (ext == ".stl")
    mesh = io::read_stl(path, progress);
  else if (ext == ".off")
    mesh = io::read_off(path, progress);
  else if (ext == ".ply")
    mesh = io::read_ply_mesh(path, progress);
  else if (is_cloud_extension(ext))
    io::fail(path, "is a point cloud (" + ext + "), not a mesh (expected .obj, .stl, .off, .ply)");
  else
    unknown_format(path, ext);
  check_mesh(mesh, path);
  return mesh;
}

Cloud read_object_file(const std::string& path, const SamplingParams& params, const ProgressFn& progress) {
  if (is_mesh_file(path)) return sample_mesh(read_mesh(path, progress), params, path);
  return read_cloud(path, progress);
}

}  // namespace graspmap
