// OFF meshes ("OFF", optionally with C/N/ST prefixes): counts "nv nf ne", nv vertex lines
// (extra values such as colours ignored), nf face lines "n i0 ... i(n-1) [colour]".
#include <algorithm>

#include "io/file_formats.hpp"
#include "io/io_util.hpp"

namespace graspmap::io {

Mesh parse_off(std::string_view text, const std::string& path, const ProgressFn& progress_fn) {
  ReadProgress progress(progress_fn, text.size());
  LineReader lines(text, 0, &progress);
  std::string_view line;
  std::vector<std::string_view> tok;
  const auto next_tokens = [&] {
    while (lines.next(line)) {
      split_tokens(strip_comment(line), tok);
      if (!tok.empty()) return true;
    }
    return false;
  };
  const auto at = [&] { return "line " + std::to_string(lines.line_number()) + ": "; };
  if (!next_tokens() || tok[0].size() < 3 || tok[0].substr(tok[0].size() - 3) != "OFF" ||
      tok[0].find('4') != std::string_view::npos || tok[0].find('n') != std::string_view::npos)
    fail(path, "not an OFF file (expected an 'OFF' header line)");
  std::vector<std::string_view> counts(tok.begin() + 1, tok.end());
  if (counts.empty()) {
    if (!next_tokens()) fail(path, "truncated: no vertex/face counts after 'OFF'");
    counts = tok;
  }
  long long nv = 0, nf = 0;
  if (counts.size() < 2 || !parse_int(counts[0], nv) || !parse_int(counts[1], nf) || nv < 0 || nf < 0)
    fail(path, at() + "expected the counts 'vertices faces edges'");
  Mesh mesh;
  mesh.vertices.reserve(std::min<std::size_t>(std::size_t(nv), text.size() / 6 + 1));
  for (long long i = 0; i < nv; ++i) {
    if (!next_tokens())
      fail(path,
           "truncated: expected " + std::to_string(nv) + " vertices, file ends after " + std::to_string(i));
    if (tok.size() < 3) fail(path, at() + "vertex needs 3 coordinates");
    double c[3];
    for (int k = 0; k < 3; ++k)
      if (!parse_double(tok[std::size_t(k)], c[k]))
        fail(path, at() + "expected a number, got " + quote(tok[std::size_t(k)]));
    mesh.vertices.emplace_back(c[0], c[1], c[2]);
  }
  std::vector<int> poly;
  for (long long f = 0; f < nf; ++f) {
    if (!next_tokens())
      fail(path,
           "truncated: expected " + std::to_string(nf) + " faces, file ends after " + std::to_string(f));
    long long n = 0;
    if (!parse_int(tok[0], n) || n < 3 || std::size_t(n) + 1 > tok.size())
      fail(path, at() + "expected 'n i0 ... i(n-1)' with n >= 3");
    poly.clear();
    for (long long k = 1; k <= n; ++k) {
      long long idx = 0;
      if (!parse_int(tok[std::size_t(k)], idx))
        fail(path, at() + "expected a vertex index, got " + quote(tok[std::size_t(k)]));
      if (idx < 0 || idx >= nv)
        fail(path, at() + "face vertex index " + std::to_string(idx) + " out of range (" +
                       std::to_string(nv) + " vertices)");
      poly.push_back(int(idx));
    }
    append_fan(poly, mesh.faces);
  }
  progress.finish();
  return mesh;
}

Mesh read_off(const std::string& path, const ProgressFn& progress) {
  return parse_off(read_file(path), path, progress);
}

}  // namespace graspmap::io
