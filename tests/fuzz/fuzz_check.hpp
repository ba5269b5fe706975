#pragma once
// What the fuzz targets hold the readers to, whatever the input: a graspmap::Error whose message
// is one line starting with "<source>: " is an expected outcome; any other exception escapes
// LLVMFuzzerTestOneInput (std::terminate), and a broken promise about a result aborts, so that
// libFuzzer records the input as a crash. ASan/UBSan report the rest.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "graspmap/cloud.hpp"
#include "graspmap/error.hpp"

namespace graspmap::fuzz {

[[noreturn]] inline void broken(const char* what, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: broken promise: %s\n", file, line, what);
  std::abort();
}

#define FUZZ_CHECK(cond) ((cond) ? void(0) : ::graspmap::fuzz::broken(#cond, __FILE__, __LINE__))

inline std::string_view bytes_of(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// Runs `parse`, checks its result with `check`; a graspmap::Error must name `source` on one line.
template <class Parse, class Check>
void expect_result_or_error(const std::string& source, Parse&& parse, Check&& check) {
  try {
    check(parse());
  } catch (const Error& e) {
    const std::string_view message = e.what();
    FUZZ_CHECK(message.substr(0, source.size() + 2) == source + ": ");
    FUZZ_CHECK(message.find_first_of("\n\r") == std::string_view::npos);
  }
}

/// A cloud reader's result: some points, all finite; no normals or one unit normal per point.
inline void check_cloud(const Cloud& cloud) {
  FUZZ_CHECK(!cloud.points.empty());
  for (const Eigen::Vector3d& p : cloud.points) FUZZ_CHECK(p.allFinite());
  FUZZ_CHECK(cloud.normals.empty() || cloud.normals.size() == cloud.points.size());
  for (const Eigen::Vector3d& n : cloud.normals) FUZZ_CHECK(std::abs(n.norm() - 1.0) < 1e-9);
  if (cloud.viewpoint) FUZZ_CHECK(cloud.viewpoint->allFinite());
}

/// A mesh reader's result: every face index names a vertex (read_mesh then checks the rest:
/// some faces, finite vertices).
inline void check_mesh(const Mesh& mesh) {
  const int nv = int(mesh.vertices.size());
  FUZZ_CHECK(mesh.vertices.size() == std::size_t(nv));
  for (const Eigen::Vector3i& f : mesh.faces)
    for (int k = 0; k < 3; ++k) FUZZ_CHECK(f[k] >= 0 && f[k] < nv);
}

}  // namespace graspmap::fuzz
