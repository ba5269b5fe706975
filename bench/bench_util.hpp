#pragma once
// Small helpers shared by the study programs in bench/ (not part of the library): the YCB mesh
// list, medians, wall and CPU clocks, option parsing and atomic JSON output.
#include <fmt/core.h>
#include <sys/resource.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "graspmap/atomic_file.hpp"
#include "graspmap/error.hpp"

namespace graspmap::bench {

namespace fs = std::filesystem;

#ifndef GRASPMAP_SOURCE_DIR
#define GRASPMAP_SOURCE_DIR "."
#endif

inline std::string default_data_dir() { return GRASPMAP_SOURCE_DIR "/../shared/data"; }
inline std::string default_gripper() { return GRASPMAP_SOURCE_DIR "/grippers/robotiq-2f85.yaml"; }

/// One mesh per YCB object folder (folders whose name starts with a digit), sorted by name:
/// the *_visual.obj, else the *_converted.ply.
inline std::vector<fs::path> ycb_meshes(const fs::path& objects) {
  std::vector<fs::path> dirs, out;
  for (const auto& e : fs::directory_iterator(objects))
    if (e.is_directory() && std::isdigit(static_cast<unsigned char>(e.path().filename().string()[0])))
      dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  for (const auto& d : dirs) {
    fs::path visual, converted;
    for (const auto& f : fs::directory_iterator(d)) {
      const std::string name = f.path().filename().string();
      if (name.ends_with("_visual.obj")) visual = f.path();
      if (name.ends_with("_converted.ply")) converted = f.path();
    }
    if (!visual.empty())
      out.push_back(visual);
    else if (!converted.empty())
      out.push_back(converted);
  }
  return out;
}

/// Median (upper median for an even count); 0 for an empty list.
inline double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

inline double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// User + system CPU time of the whole process so far (all threads), seconds.
inline double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// Writes `j` (indented) to `path` atomically; throws graspmap::Error naming the file.
inline void write_json(const nlohmann::json& j, const std::string& path) {
  AtomicFile out(path);
  out.write(j.dump(1) + "\n");
  out.commit();
}

/// Minimal "--name value" parser: call next() for an option's value.
class Args {
 public:
  Args(int argc, char** argv) : argc_(argc), argv_(argv) {}
  bool more() const { return i_ + 1 < argc_; }
  std::string take() { return argv_[++i_]; }
  std::string next() {
    if (i_ + 1 >= argc_) throw Error(fmt::format("missing value after {}", argv_[i_]));
    return argv_[++i_];
  }
  double number() {
    const std::string option = argv_[i_], text = next();
    try {
      std::size_t used = 0;
      const double v = std::stod(text, &used);
      if (used == text.size()) return v;
    } catch (const std::exception&) {
    }
    throw Error(fmt::format("{}: expected a number, got '{}'", option, text));
  }
  int integer() { return int(number()); }

 private:
  int argc_;
  char** argv_;
  int i_ = 0;
};

/// Parses the command line: `option(name, args)` takes the option's values from `args` and
/// returns false for an option it does not know. Returns false, after printing one line on stderr
/// (an unknown option, a missing or malformed value), when the program should exit with 2.
template <class OptionFn>
bool parse_options(int argc, char** argv, OptionFn&& option) {
  try {
    Args args(argc, argv);
    while (args.more()) {
      const std::string a = args.take();
      if (!option(a, args)) {
        fmt::print(stderr, "unknown option {}\n", a);
        return false;
      }
    }
  } catch (const Error& e) {
    fmt::print(stderr, "{}\n", e.what());
    return false;
  }
  return true;
}

}  // namespace graspmap::bench
