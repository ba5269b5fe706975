#include "shipped_grippers.hpp"

#include <algorithm>
#include <cstdlib>

#include "graspmap/error.hpp"

namespace graspmap::cli {

namespace fs = std::filesystem;

fs::path shipped_gripper_dir() {
  if (const char* env = std::getenv("GRASPMAP_GRIPPER_DIR"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const fs::path bin = exe.parent_path();
  for (const fs::path& dir : {bin.parent_path() / "share/graspmap/grippers", bin / "share/graspmap/grippers"})
    if (fs::is_directory(dir, ec)) return dir;
  return {};
}

std::vector<std::string> shipped_gripper_names() {
  std::vector<std::string> names;
  const fs::path dir = shipped_gripper_dir();
  std::error_code ec;
  if (dir.empty() || !fs::is_directory(dir, ec)) return names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string resolve_gripper(const std::string& name_or_path) {
  std::error_code ec;
  if (fs::exists(name_or_path, ec)) return name_or_path;
  const bool bare_name =
      name_or_path.find('/') == std::string::npos && fs::path(name_or_path).extension() != ".yaml";
  if (!bare_name) return name_or_path;  // load_gripper reports the missing file
  const fs::path dir = shipped_gripper_dir();
  if (!dir.empty() && fs::exists(dir / (name_or_path + ".yaml"), ec))
    return (dir / (name_or_path + ".yaml")).string();
  std::string list;
  for (const std::string& n : shipped_gripper_names()) list += (list.empty() ? "" : ", ") + n;
  throw Error("--gripper: '" + name_or_path + "' is neither a file nor a shipped gripper (" +
              (list.empty() ? std::string("none found: set GRASPMAP_GRIPPER_DIR") : list) + ")");
}

}  // namespace graspmap::cli
