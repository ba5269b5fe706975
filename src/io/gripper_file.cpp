// Reading a gripper file; parsing and validation are in gripper_yaml.cpp.
#include "graspmap/gripper_io.hpp"
#include "graspmap/input_file.hpp"

namespace graspmap {

GripperModel load_gripper(const std::string& path) { return parse_gripper(read_input_file(path), path); }

}  // namespace graspmap
