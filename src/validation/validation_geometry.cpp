// The object's collision model for physics trials: hull files, a mesh's convex hull, or convex
// pieces / spheres of the object file's points (include/graspmap/collision_model.hpp).
#include <fmt/core.h>

#include "graspmap/cloud.hpp"
#include "graspmap/cloud_io.hpp"
#include "graspmap/collision_model.hpp"
#include "graspmap/error.hpp"
#include "graspmap/preprocess.hpp"

namespace graspmap {

namespace {

// A model of the object's surface points with their outward normals, in the map's object frame:
// convex pieces (convex_pieces_from_points), or spheres moved inward by the radius
// (spheres_from_points with normals), so that their outer surface lies on the scanned surface.
ObjectGeometry cloud_geometry(const std::string& object_file, const Eigen::Isometry3d& object_from_input,
                              const CollisionModelParams& p) {
  const bool spheres = p.cloud_model == "spheres";
  if (!spheres && p.cloud_model != "pieces")
    throw Error(fmt::format("collision model: expected 'pieces' or 'spheres', got '{}'", p.cloud_model));
  SamplingParams sampling;  // meshes: sampled denser than the model's spacing
  sampling.spacing = spheres ? 0.5 * p.sphere_radius : 0.002;
  Cloud cloud = read_object_file(object_file, sampling);
  if (p.segment) cloud = segment_object(cloud, SegmentParams{});
  if (cloud.normals.size() != cloud.points.size()) {
    NormalParams np;
    np.viewpoint = cloud.viewpoint;
    estimate_normals(cloud, np);
  }
  std::vector<Eigen::Vector3d> points, normals;
  points.reserve(cloud.points.size());
  normals.reserve(cloud.points.size());
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    points.push_back(object_from_input * cloud.points[i]);
    normals.push_back(object_from_input.linear() * cloud.normals[i]);
  }
  if (!spheres) {
    ObjectGeometry g = convex_pieces_from_points(points, normals, p.concavity, p.piece_depth);
    g.source = fmt::format("convex pieces of the points of {}: {}", object_file, g.source);
    return g;
  }
  ObjectGeometry g = spheres_from_points(points, normals, p.sphere_radius);
  g.source = fmt::format("spheres: {} of radius {} m on the points of {}", g.sphere_centers.size(),
                         p.sphere_radius, object_file);
  return g;
}

}  // namespace

ObjectGeometry object_collision_geometry(const std::string& object_file, const GraspMap& map,
                                         const CollisionModelParams& params) {
  Eigen::Isometry3d input_from_object = Eigen::Isometry3d::Identity();
  input_from_object.linear() = map.input_from_object.topLeftCorner<3, 3>();
  input_from_object.translation() = map.input_from_object.topRightCorner<3, 1>();
  const Eigen::Isometry3d object_from_input = input_from_object.inverse();
  if (!params.hulls.empty()) {
    ObjectGeometry g = load_collision_hulls(params.hulls, object_from_input);
    g.source = fmt::format("collision hulls: {} ({} piece{})", params.hulls, g.hulls.size(),
                           g.hulls.size() == 1 ? "" : "s");
    return g;
  }
  if (params.object_hull) {
    ObjectGeometry g = convex_hull_of_mesh(object_file, object_from_input);
    g.source =
        fmt::format("convex hull of the mesh {} (1 piece, {} vertices)", object_file, g.hulls.front().size());
    return g;
  }
  return cloud_geometry(object_file, object_from_input, params);
}

}  // namespace graspmap
