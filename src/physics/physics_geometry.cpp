// Object collision geometry for the physics trial: convex hull pieces read from a folder, or a
// sphere set over surface points (include/graspmap/physics.hpp, docs/validation.md).
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <system_error>
#include <unordered_map>

#include "common/parameter_check.hpp"
#include "geometry/convex_solid.hpp"
#include "graspmap/cloud.hpp"
#include "graspmap/cloud_io.hpp"
#include "graspmap/error.hpp"
#include "graspmap/physics.hpp"
#include "physics/physics_points.hpp"

namespace graspmap {

namespace physics {

std::vector<std::size_t> thin_points(const std::vector<Eigen::Vector3d>& points, double spacing) {
  std::unordered_map<Eigen::Vector3i, std::vector<std::size_t>, KeyHash, KeyEq> grid;
  std::vector<std::size_t> kept;
  const double s2 = spacing * spacing;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3i key = (points[i] / spacing).array().floor().cast<int>();
    bool near = false;
    for (int dx = -1; dx <= 1 && !near; ++dx)
      for (int dy = -1; dy <= 1 && !near; ++dy)
        for (int dz = -1; dz <= 1 && !near; ++dz) {
          const auto it = grid.find(key + Eigen::Vector3i(dx, dy, dz));
          if (it == grid.end()) continue;
          for (std::size_t j : it->second)
            if ((points[j] - points[i]).squaredNorm() < s2) {
              near = true;
              break;
            }
        }
    if (near) continue;
    grid[key].push_back(i);
    kept.push_back(i);
  }
  return kept;
}

}  // namespace physics

namespace {

using physics::thin_points;

std::string lower_extension(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

void check_sphere_input(const std::vector<Eigen::Vector3d>& points, double radius) {
  require_parameter(radius > 0 && std::isfinite(radius), "spheres_from_points", "radius", "> 0 and finite",
                    radius);
  if (points.empty()) throw Error("spheres_from_points: no points");
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw Error("spheres_from_points: point " + std::to_string(i) + " is not finite");
}

}  // namespace

ObjectGeometry load_collision_hulls(const std::string& dir, const Eigen::Isometry3d& object_from_input) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(dir + ": " + (fs::exists(dir, ec) ? "not a folder" : "no such folder") +
                " (expected a folder of convex *.obj / *.stl collision hulls)");
  std::vector<fs::path> files;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string ext = lower_extension(it->path());
    if ((ext == ".obj" || ext == ".stl") && it->is_regular_file(ec)) files.push_back(it->path());
  }
  if (ec) throw Error(dir + ": cannot list the folder: " + ec.message());
  if (files.empty()) throw Error(dir + ": no *.obj or *.stl collision hulls in the folder");
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
    return a.filename().string() < b.filename().string();
  });

  ObjectGeometry geometry;
  geometry.source = dir;
  for (const fs::path& file : files) {
    const Mesh mesh = read_mesh(file.string());  // throws naming the file
    std::vector<Eigen::Vector3d> vertices;
    vertices.reserve(mesh.vertices.size());
    for (const auto& v : mesh.vertices) vertices.push_back(object_from_input * v);
    ConvexSolid solid;
    if (!convex_solid(vertices, solid))
      throw Error(file.string() + ": collision hull is flat or degenerate (" +
                  std::to_string(vertices.size()) + " vertices, no solid convex hull)");
    geometry.hulls.push_back(std::move(solid.vertices));  // the hull's own vertices only
  }
  return geometry;
}

ObjectGeometry convex_hull_of_mesh(const std::string& mesh_file, const Eigen::Isometry3d& object_from_input) {
  if (!is_mesh_file(mesh_file))
    throw Error(mesh_file +
                ": not a mesh (.obj, .stl, .off, .ply with faces): no vertices to take the convex hull of");
  const Mesh mesh = read_mesh(mesh_file);  // throws naming the file
  std::vector<Eigen::Vector3d> vertices;
  vertices.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) vertices.push_back(object_from_input * v);
  ConvexSolid solid;
  if (!convex_solid(vertices, solid))
    throw Error(mesh_file + ": the mesh is flat or degenerate (" + std::to_string(vertices.size()) +
                " vertices, no solid convex hull)");
  ObjectGeometry geometry;
  geometry.hulls.push_back(std::move(solid.vertices));
  geometry.source = mesh_file;
  return geometry;
}

ObjectGeometry spheres_from_points(const std::vector<Eigen::Vector3d>& points, double radius) {
  check_sphere_input(points, radius);
  ObjectGeometry geometry;
  for (std::size_t i : thin_points(points, radius)) geometry.sphere_centers.push_back(points[i]);
  geometry.sphere_radius = radius;
  geometry.source = std::to_string(geometry.sphere_centers.size()) + " spheres of radius " +
                    format_parameter(radius) + " m";
  return geometry;
}

ObjectGeometry spheres_from_points(const std::vector<Eigen::Vector3d>& points,
                                   const std::vector<Eigen::Vector3d>& normals, double radius) {
  check_sphere_input(points, radius);
  if (normals.size() != points.size())
    throw Error("spheres_from_points: " + std::to_string(normals.size()) + " normals for " +
                std::to_string(points.size()) + " points");
  ObjectGeometry geometry;
  for (std::size_t i : thin_points(points, radius)) {
    const double n = normals[i].norm();
    if (!(n > 0.5 && n < 2.0))  // not a unit normal: a zero or corrupted vector
      throw Error("spheres_from_points: normal " + std::to_string(i) + " is not a unit vector");
    geometry.sphere_centers.push_back(points[i] - radius * normals[i] / n);
  }
  geometry.sphere_radius = radius;
  geometry.source = std::to_string(geometry.sphere_centers.size()) + " spheres of radius " +
                    format_parameter(radius) + " m (inset)";
  return geometry;
}

const char* to_string(TrialOutcome outcome) {
  switch (outcome) {
    case TrialOutcome::Success:
      return "success";
    case TrialOutcome::Infeasible:
      return "infeasible";
    case TrialOutcome::NoGrasp:
      return "no_grasp";
    case TrialOutcome::DroppedLift:
      return "dropped_lift";
    case TrialOutcome::DroppedHold:
      return "dropped_hold";
    case TrialOutcome::DroppedShake:
      return "dropped_shake";
    case TrialOutcome::Slipped:
      return "slipped";
    case TrialOutcome::TableCollision:
      return "table_collision";
  }
  return "unknown";
}

}  // namespace graspmap
