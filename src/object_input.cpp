#include "graspmap/object_input.hpp"

#include "graspmap/error.hpp"

namespace graspmap {

ObjectModel load_object(const std::string& path, const ObjectInputParams& params) {
  Cloud cloud = read_object_file(path, params.sampling);
  if (params.viewpoint) cloud.viewpoint = params.viewpoint;
  if (params.segment) cloud = segment_object(cloud, params.segmentation);
  if (params.downsample > 0) cloud = downsample(cloud, params.downsample);
  if (cloud.normals.size() != cloud.points.size() || params.recompute_normals) {
    NormalParams normal_params = params.normals;
    if (!normal_params.viewpoint) normal_params.viewpoint = cloud.viewpoint;
    estimate_normals(cloud, normal_params);
  }
  try {
    return ObjectModel(cloud, params.object);
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
}

}  // namespace graspmap
