#pragma once
// The front of the pipeline in one call: file -> cloud -> (segmentation, downsampling, normals)
// -> object model. What `graspmap compute` does with its input.
#include <optional>
#include <string>

#include "graspmap/cloud.hpp"
#include "graspmap/object_model.hpp"
#include "graspmap/preprocess.hpp"

namespace graspmap {

struct ObjectInputParams {
  SamplingParams sampling;                    ///< for meshes
  double downsample = 0;                      ///< voxel spacing (m); 0 = keep every point
  bool segment = false;                       ///< remove the dominant plane, keep one cluster
  SegmentParams segmentation;
  std::optional<Eigen::Vector3d> viewpoint;   ///< overrides the file's VIEWPOINT
  bool recompute_normals = false;             ///< ignore the file's normals
  NormalParams normals;
  ObjectParams object;
};

/// Reads and prepares an object. Throws graspmap::Error naming the file and the problem.
ObjectModel load_object(const std::string& path, const ObjectInputParams& params);

}  // namespace graspmap
