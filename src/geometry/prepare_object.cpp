#include "graspmap/error.hpp"
#include "graspmap/preprocess.hpp"

namespace graspmap {

ObjectModel prepare_object(Cloud cloud, const ObjectInputParams& params) {
  if (params.viewpoint) cloud.viewpoint = params.viewpoint;
  std::optional<SupportPlane> table;
  if (params.segment) cloud = segment_object(cloud, params.segmentation, &table.emplace());
  if (params.downsample > 0) cloud = downsample(cloud, params.downsample);
  if (cloud.normals.size() != cloud.points.size() || params.recompute_normals) {
    NormalParams normal_params = params.normals;
    if (!normal_params.viewpoint) normal_params.viewpoint = cloud.viewpoint;
    estimate_normals(cloud, normal_params);
  }
  ObjectParams object = params.object;
  if (!object.support) object.support = choose_support(cloud, params.support, table);
  return ObjectModel(cloud, object);  // its messages name cloud.source already
}

}  // namespace graspmap
