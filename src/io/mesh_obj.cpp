// Wavefront OBJ meshes: "v x y z", "f a b c ..." with "i", "i/j", "i//k", "i/j/k" vertex
// references (1-based; negative = relative to the last vertex); polygons fan-triangulated.
// Everything else (vt, vn, groups, materials, lines) is ignored.
#include "io/file_formats.hpp"
#include "io/io_util.hpp"

namespace graspmap::io {

Mesh parse_obj(std::string_view text, const std::string& path, const ProgressFn& progress_fn) {
  ReadProgress progress(progress_fn, text.size());
  LineReader lines(text, 0, &progress);
  std::string_view line;
  std::vector<std::string_view> tok;
  std::vector<int> poly;
  Mesh mesh;
  while (lines.next(line)) {
    split_tokens(strip_comment(line), tok);
    if (tok.empty()) continue;
    const auto at = [&] { return "line " + std::to_string(lines.line_number()) + ": "; };
    if (tok[0] == "v") {
      if (tok.size() < 4) fail(path, at() + "vertex needs 3 coordinates");
      double c[3];
      for (int i = 0; i < 3; ++i)
        if (!parse_double(tok[std::size_t(i) + 1], c[i]))
          fail(path, at() + "expected a number, got " + quote(tok[std::size_t(i) + 1]));
      mesh.vertices.emplace_back(c[0], c[1], c[2]);
    } else if (tok[0] == "f") {
      if (tok.size() < 4) fail(path, at() + "face needs at least 3 vertices");
      poly.clear();
      const long long nv = (long long)mesh.vertices.size();
      for (std::size_t i = 1; i < tok.size(); ++i) {
        const std::string_view ref = tok[i].substr(0, tok[i].find('/'));
        long long idx = 0;
        if (!parse_int(ref, idx) || idx == 0) fail(path, at() + "bad face vertex reference " + quote(tok[i]));
        const long long zero_based = idx < 0 ? nv + idx : idx - 1;
        if (zero_based < 0 || zero_based >= nv)
          fail(path, at() + "face vertex index " + std::to_string(idx) + " out of range (" +
                         std::to_string(nv) + " vertices so far)");
        poly.push_back(int(zero_based));
      }
      append_fan(poly, mesh.faces);
    }
  }
  progress.finish();
  return mesh;
}

Mesh read_obj(const std::string& path, const ProgressFn& progress) {
  return parse_obj(read_file(path), path, progress);
}

}  // namespace graspmap::io
