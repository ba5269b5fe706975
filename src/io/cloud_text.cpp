// Plain-text clouds (.xyz .txt .pts): "x y z [nx ny nz]" per line, whitespace or comma
// separated; '#' comments and blank lines ignored; a leading point-count line (.pts) and a
// leading column-name line ("x,y,z") are skipped.
#include "io/file_formats.hpp"
#include "io/io_util.hpp"

namespace graspmap::io {

Cloud parse_text_cloud(std::string_view text, const std::string& path, const ProgressFn& progress_fn) {
  ReadProgress progress(progress_fn, text.size());
  LineReader lines(text, 0, &progress);
  std::string_view line;
  std::vector<std::string_view> tok;
  std::vector<Eigen::Vector3d> pts, nrm;
  std::size_t columns = 0;  // 3 or 6, fixed by the first point line
  bool first = true;
  double v[6];
  while (lines.next(line)) {
    split_tokens(strip_comment(line), tok, true);
    if (tok.empty()) continue;
    const auto at = [&] { return "line " + std::to_string(lines.line_number()) + ": "; };
    if (first) {
      first = false;
      long long count = 0;
      if (tok.size() == 1 && parse_int(tok[0], count)) continue;  // .pts point count
      bool names = true;
      for (std::string_view t : tok) names = names && !parse_double(t, v[0]);
      if (names) continue;  // column names
    }
    if (columns == 0) {
      if (tok.size() != 3 && tok.size() != 6)
        fail(path, at() + "expected 3 or 6 values (x y z [nx ny nz]), got " + std::to_string(tok.size()));
      columns = tok.size();
    } else if (tok.size() != columns) {
      fail(path, at() + "expected " + std::to_string(columns) + " values, got " + std::to_string(tok.size()));
    }
    for (std::size_t i = 0; i < columns; ++i)
      if (!parse_double(tok[i], v[i])) fail(path, at() + "expected a number, got " + quote(tok[i]));
    pts.emplace_back(v[0], v[1], v[2]);
    if (columns == 6) nrm.emplace_back(v[3], v[4], v[5]);
  }
  progress.finish();
  return make_cloud(std::move(pts), std::move(nrm), path);
}

Cloud read_text_cloud(const std::string& path, const ProgressFn& progress) {
  return parse_text_cloud(read_file(path), path, progress);
}

}  // namespace graspmap::io
