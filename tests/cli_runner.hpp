#pragma once
// Running the graspmap command line from tests: exit code, stdout and stderr of one run, and
// writing clouds as "x y z nx ny nz" text files for it.
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "graspmap/cloud.hpp"
#include "test_util.hpp"

namespace graspmap::test {

struct CliRun {
  int code = -1;
  std::string out, err;
};

/// The whole content of a file ("" when it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `launcher GRASPMAP_CLI args` (launcher: e.g. "mpirun -np 2", or none) with stdout and
/// stderr captured through files in `dir`.
inline CliRun run_cli(const std::string& args, const TempDir& dir, const std::string& launcher = "") {
  const std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
  const std::string cmd = launcher + (launcher.empty() ? "" : " ") + std::string(GRASPMAP_CLI) + " " + args +
                          " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

/// Number of newline characters in `s`.
inline int lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

/// Writes the cloud with its normals as "x y z nx ny nz" lines (full precision); returns the path.
inline std::string write_xyz(const TempDir& dir, const std::string& name, const Cloud& cloud) {
  std::ostringstream text;
  text.precision(17);
  for (std::size_t i = 0; i < cloud.points.size(); ++i)
    text << cloud.points[i].x() << ' ' << cloud.points[i].y() << ' ' << cloud.points[i].z() << ' '
         << cloud.normals[i].x() << ' ' << cloud.normals[i].y() << ' ' << cloud.normals[i].z() << '\n';
  return dir.write(name, text.str());
}

}  // namespace graspmap::test
