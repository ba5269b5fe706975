// Object collision geometry for the physics trial: convex hull pieces read from a folder, a shell
// of convex surface patches or a sphere set over surface points (include/graspmap/physics.hpp,
// docs/validation.md).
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

namespace graspmap {
namespace {

std::string lower_extension(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

/// Greedy thinning in input order: a point is kept unless a kept point lies nearer than
/// `spacing` (hash grid of cell `spacing`). Returns the kept indices.
struct KeyHash {
  std::size_t operator()(const Eigen::Vector3i& k) const {
    return std::size_t(k.x()) * 73856093u ^ std::size_t(k.y()) * 19349663u ^ std::size_t(k.z()) * 83492791u;
  }
};
struct KeyEq {
  bool operator()(const Eigen::Vector3i& a, const Eigen::Vector3i& b) const { return a == b; }
};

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

void check_sphere_input(const std::vector<Eigen::Vector3d>& points, double radius) {
  require_parameter(radius > 0 && std::isfinite(radius), "spheres_from_points", "radius", "> 0 and finite",
                    radius);
  if (points.empty()) throw Error("spheres_from_points: no points");
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw Error("spheres_from_points: point " + std::to_string(i) + " is not finite");
}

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
    groups[std::size_t(2 * axis + (normals[i][axis] < 0))].push_back(i);
  }
  for (const std::vector<std::size_t>& group : groups) {
    std::vector<Eigen::Vector3d> members;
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

ObjectGeometry surface_patches_from_points(const std::vector<Eigen::Vector3d>& points,
                                           const std::vector<Eigen::Vector3d>& normals, double spacing,
                                           double thickness) {
  const char* what = "surface_patches_from_points";
  require_parameter(spacing > 0 && std::isfinite(spacing), what, "spacing", "> 0 and finite", spacing);
  require_parameter(thickness > 0 && std::isfinite(thickness), what, "thickness", "> 0 and finite",
                    thickness);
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
  // Every point within 1.5 x spacing of its seed, found through a hash grid of that cell size. Every
  // point lies within `spacing` of a seed (thin_points), so neighbouring patches overlap by at
  // least spacing / 2 and leave no gaps where the points are denser than that.
  const double radius = 1.5 * spacing;
  std::unordered_map<Eigen::Vector3i, std::vector<std::size_t>, KeyHash, KeyEq> grid;
  const auto key = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector3i((p / radius).array().floor().cast<int>());
  };
  for (std::size_t i = 0; i < points.size(); ++i) grid[key(points[i])].push_back(i);
  const std::vector<double> depth = inward_depths(points, normals, thickness, spacing);
  ObjectGeometry geometry;
  geometry.shell = true;
  const double r2 = radius * radius;
  for (std::size_t seed : thin_points(points, spacing)) {
    std::vector<Eigen::Vector3d> patch;
    const Eigen::Vector3i k = key(points[seed]);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find(k + Eigen::Vector3i(dx, dy, dz));
          if (it == grid.end()) continue;
          for (std::size_t j : it->second)
            if ((points[j] - points[seed]).squaredNorm() <= r2) {
              patch.push_back(points[j]);
              patch.push_back(points[j] - depth[j] * normals[j].normalized());
            }
        }
    ConvexSolid solid;
    if (convex_solid(patch, solid)) geometry.hulls.push_back(std::move(solid.vertices));
  }
  if (geometry.hulls.empty())
    throw Error(std::string(what) + ": no patch has a solid hull (" + std::to_string(points.size()) +
                " points: too few, or collinear)");
  geometry.source = std::to_string(geometry.hulls.size()) + " surface patches of " +
                    format_parameter(spacing) + " m, " + format_parameter(thickness) + " m thick";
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
