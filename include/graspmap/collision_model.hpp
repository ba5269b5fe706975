#pragma once
// The object's collision model for physics trials (docs/validation.md, "The model"): convex hull
// files, the convex hull of a mesh, or a model of the object file's points (convex pieces or
// spheres). Shared by `graspmap validate` and the physics success of `graspmap design`.
#include <Eigen/Geometry>
#include <string>

#include "graspmap/map.hpp"
#include "graspmap/physics.hpp"

namespace graspmap {

struct CollisionModelParams {
  /// A folder of convex hull meshes (*.obj / *.stl, in the object file's frame); empty: not used.
  std::string hulls;
  /// Without hulls: one convex hull of the object mesh's vertices (exact for convex objects).
  bool object_hull = false;
  /// Otherwise a model of the object file's points (meshes sampled at 2 mm, or half the sphere
  /// radius): "pieces" (convex_pieces_from_points) or "spheres" (spheres_from_points).
  std::string cloud_model = "pieces";
  double concavity = 0.005;      ///< m, convex pieces: how far a piece may reach outside the points
  double piece_depth = 0.03;     ///< m, convex pieces: inward depth of the points' copies (at most)
  double sphere_radius = 0.004;  ///< m, spheres: radius and spacing
  bool segment = false;          ///< a model of the points: remove the table plane first
};

/// The collision model of `object_file` (the file `map` was built from) in the map's object frame
/// (GraspMap::input_from_object), with its `source` set to a one-line description. Throws
/// graspmap::Error naming the file or folder.
ObjectGeometry object_collision_geometry(const std::string& object_file, const GraspMap& map,
                                         const CollisionModelParams& params);

}  // namespace graspmap
