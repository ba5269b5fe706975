#pragma once
// The grippers shipped with graspmap (grippers/*.yaml), found relative to the running binary:
// PREFIX/bin/graspmap reads PREFIX/share/graspmap/grippers, build/graspmap reads
// build/share/graspmap/grippers (copied there by the build). GRASPMAP_GRIPPER_DIR overrides both.
#include <filesystem>
#include <string>
#include <vector>

namespace graspmap::cli {

/// The folder of the shipped gripper files, or empty when none is found.
std::filesystem::path shipped_gripper_dir();

/// Names of the shipped grippers ("franka-hand", ...), sorted.
std::vector<std::string> shipped_gripper_names();

/// Resolves a gripper argument: an existing file, or the name of a shipped gripper. Throws
/// graspmap::Error for a bare name that is neither, listing the shipped names; other paths are
/// returned as they are (load_gripper reports the missing file).
std::string resolve_gripper(const std::string& name_or_path);

}  // namespace graspmap::cli
