#pragma once
// Grade weight files (graspmap::io): config/grade-weights.yaml's format (docs/measures.md).
#include <string>

#include "graspmap/measures.hpp"

namespace graspmap {

/// Reads weights from YAML ("weights: {alignment_min: 0.3, ...}"); unknown names are errors.
GradeWeights load_grade_weights(const std::string& path);

}  // namespace graspmap
