// Reading a gripper file; parsing and validation are in gripper_yaml.cpp.
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "graspmap/error.hpp"
#include "graspmap/gripper_io.hpp"

namespace graspmap {

GripperModel load_gripper(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error("cannot open '" + path + "': " + std::strerror(EISDIR));
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open '" + path + "': " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw Error("cannot read '" + path + "': " + std::strerror(errno));
  return parse_gripper(text.str(), path);
}

}  // namespace graspmap
