#pragma once
// Gripper description files (graspmap::io): the YAML of docs/gripper.md.
#include <string>

#include "graspmap/gripper.hpp"

namespace graspmap {

/// Parses and validates a gripper description. `source` names it in messages. Unknown keys,
/// missing fields, negative or impossible dimensions throw graspmap::Error naming the field,
/// e.g. "robotiq.yaml: field 'pad.width': must be > 0, got -0.01 (line 12)" (docs/gripper.md).
GripperModel parse_gripper(const std::string& yaml_text, const std::string& source);
GripperModel load_gripper(const std::string& path);

}  // namespace graspmap
