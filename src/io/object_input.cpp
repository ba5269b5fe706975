#include "graspmap/object_input.hpp"
#include "graspmap/cloud_io.hpp"

namespace graspmap {

ObjectModel load_object(const std::string& path, const ObjectInputParams& params, const ProgressFn& progress,
                        const WarningFn& warning) {
  check(params);
  Cloud cloud = read_object_file(path, params.sampling, progress);
  cloud.source = path;
  return prepare_object(std::move(cloud), params, progress, warning);
}

}  // namespace graspmap
