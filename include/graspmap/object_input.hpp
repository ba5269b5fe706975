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

/// Parses the support syntax of `compute --support` and of design files: "auto", "none", "z=H"
/// (the plane at height H along `support.up`) or "plane=a,b,c,d" (input frame, (a, b, c) toward
/// the object), setting `support`'s mode and height or plane. Throws graspmap::Error
/// "<what>: expected auto, none, z=H or plane=a,b,c,d, got '<text>'" otherwise.
void parse_support(const std::string& text, SupportParams& support, const std::string& what);

}  // namespace graspmap
