#pragma once
// The front of the pipeline in one call (graspmap::io): file -> cloud -> prepare_object
// (preprocess.hpp). What `graspmap compute` does with its input.
#include <string>

#include "graspmap/cloud_io.hpp"
#include "graspmap/preprocess.hpp"

namespace graspmap {

/// Checks the parameters (check(ObjectInputParams)), reads (read_object_file with
/// params.sampling) and prepares (prepare_object, with its progress and warning callbacks) an
/// object. `progress` receives every stage on the way: reading, then segmentation, clustering and
/// normals when they run. Throws graspmap::Error naming the file and the problem.
ObjectModel load_object(const std::string& path, const ObjectInputParams& params,
                        const ProgressFn& progress = {}, const WarningFn& warning = {});

}  // namespace graspmap
