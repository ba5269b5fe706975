// STL meshes, binary (exactly 84 + 50 n bytes) or ascii ("solid ... facet ... vertex x y z").
// Identical vertices are merged so that the mesh is indexed.
#include <algorithm>
#include <array>
#include <map>

#include "io/file_formats.hpp"
#include "io/io_util.hpp"

namespace graspmap::io {
namespace {

/// Builds an indexed mesh from a triangle soup, merging bit-identical vertices.
class Welder {
 public:
  int add(const Eigen::Vector3d& v) {
    if (!v.allFinite()) {  // NaN breaks the map's ordering; read_mesh refuses the vertex
      mesh.vertices.push_back(v);
      return int(mesh.vertices.size()) - 1;
    }
    const auto [it, inserted] = ids_.try_emplace({v.x(), v.y(), v.z()}, int(mesh.vertices.size()));
    if (inserted) mesh.vertices.push_back(v);
    return it->second;
  }
  Mesh mesh;

 private:
  std::map<std::array<double, 3>, int> ids_;
};

Mesh read_binary_stl(std::string_view data, ReadProgress& progress) {
  const std::size_t n = std::size_t(decode_integer(data.data() + 80, Scalar::U32, false));
  Welder w;
  for (std::size_t t = 0; t < n; ++t) {
    progress.step(84 + 50 * t);
    const char* p = data.data() + 84 + 50 * t + 12;  // skip the facet normal
    int ids[3];
    for (int k = 0; k < 3; ++k, p += 12)
      ids[k] = w.add({decode_scalar(p, Scalar::F32, false), decode_scalar(p + 4, Scalar::F32, false),
                      decode_scalar(p + 8, Scalar::F32, false)});
    w.mesh.faces.emplace_back(ids[0], ids[1], ids[2]);
  }
  return std::move(w.mesh);
}

Mesh read_ascii_stl(std::string_view text, const std::string& path, ReadProgress& progress) {
  LineReader lines(text, 0, &progress);
  std::string_view line;
  std::vector<std::string_view> tok;
  std::vector<int> loop;
  Welder w;
  bool in_loop = false, in_facet = false, in_solid = false;
  std::size_t last_line = 0;
  while (lines.next(line)) {
    split_tokens(line, tok);
    if (tok.empty()) continue;
    last_line = lines.line_number();
    const auto at = [&] { return "line " + std::to_string(lines.line_number()) + ": "; };
    if (tok[0] == "solid") {
      in_solid = true;
    } else if (tok[0] == "endsolid") {
      if (in_facet || in_loop) fail(path, at() + "'endsolid' inside a facet");
      in_solid = false;
    } else if (tok[0] == "facet") {
      in_facet = true;
    } else if (tok[0] == "endfacet") {
      in_facet = false;
    } else if (tok[0] == "outer") {
      in_loop = true;
      loop.clear();
    } else if (tok[0] == "vertex") {
      if (!in_loop) fail(path, at() + "vertex outside 'outer loop'");
      double c[3];
      if (tok.size() != 4) fail(path, at() + "vertex needs 3 coordinates");
      for (int k = 0; k < 3; ++k)
        if (!parse_double(tok[std::size_t(k) + 1], c[k]))
          fail(path, at() + "expected a number, got " + quote(tok[std::size_t(k) + 1]));
      loop.push_back(w.add({c[0], c[1], c[2]}));
    } else if (tok[0] == "endloop") {
      if (loop.size() < 3) fail(path, at() + "facet with fewer than 3 vertices");
      append_fan(loop, w.mesh.faces);
      in_loop = false;
    }
  }
  const std::string end = "line " + std::to_string(last_line) + ": truncated: ";
  if (in_loop || in_facet) fail(path, end + "the file ends inside a facet");
  if (in_solid)
    fail(path,
         end + "the file ends without 'endsolid' (" + std::to_string(w.mesh.faces.size()) + " faces read)");
  return std::move(w.mesh);
}

}  // namespace

Mesh parse_stl(std::string_view data, const std::string& path, const ProgressFn& progress_fn) {
  ReadProgress progress(progress_fn, data.size());
  const auto done = [&](Mesh mesh) {
    progress.finish();
    return mesh;
  };
  if (data.size() >= 84) {
    const unsigned long long n = (unsigned long long)decode_integer(data.data() + 80, Scalar::U32, false);
    if (data.size() == 84 + 50 * n) return done(read_binary_stl(data, progress));
  }
  // ASCII: starts with "solid" and its beginning is text (binary floats are not).
  const std::size_t start = data.find_first_not_of(" \t\r\n");
  const bool text =
      std::all_of(data.begin(), data.begin() + std::ptrdiff_t(std::min<std::size_t>(data.size(), 1024)),
                  [](char c) { return (c >= 32 && c < 127) || c == '\n' || c == '\r' || c == '\t'; });
  if (text && start != std::string::npos && data.compare(start, 5, "solid") == 0)
    return done(read_ascii_stl(data, path, progress));
  if (data.size() < 84) fail(path, "not an STL file (too short for binary STL, not ascii STL)");
  const unsigned long long n = (unsigned long long)decode_integer(data.data() + 80, Scalar::U32, false);
  fail(path, "binary STL: header says " + std::to_string(n) + " triangles (" + std::to_string(84 + 50 * n) +
                 " bytes) but the file has " + std::to_string(data.size()) + " bytes");
}

Mesh read_stl(const std::string& path, const ProgressFn& progress) {
  return parse_stl(read_file(path), path, progress);
}

}  // namespace graspmap::io
