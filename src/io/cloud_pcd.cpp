// PCD reader: DATA ascii, binary and binary_compressed (LZF, fields stored column-wise).
#include <algorithm>
#include <cmath>
#include <optional>

#include "io/file_formats.hpp"
#include "io/io_util.hpp"
#include "io/lzf.hpp"

namespace graspmap::io {
namespace {

struct Field {
  std::string name;
  int size = 4;
  char type = 'F';
  long long count = 1;
  Scalar scalar = Scalar::F32;
};

struct PcdHeader {
  std::vector<Field> fields;
  long long width = -1, height = -1, points = -1;
  std::optional<Eigen::Vector3d> viewpoint;
  std::string data;            // ascii | binary | binary_compressed
  std::size_t data_start = 0;  // offset of the first byte after the DATA line
  std::size_t data_line = 0;   // line number of the DATA line
};

long long parse_count(const std::string& path, std::string_view key, std::string_view token) {
  long long v = 0;
  if (!parse_int(token, v) || v < 0)
    fail(path,
         "header field '" + std::string(key) + "': expected a non-negative integer, got " + quote(token));
  return v;
}

void expect_values(const std::string& path, std::string_view key, std::size_t got, std::size_t want) {
  if (got != want)
    fail(path, "header field '" + std::string(key) + "': expected " + std::to_string(want) +
                   " values (one per field), got " + std::to_string(got));
}

std::optional<Scalar> scalar_of(char type, int size) {
  switch (type) {
    case 'F':
      return size == 4 ? std::optional(Scalar::F32) : size == 8 ? std::optional(Scalar::F64) : std::nullopt;
    case 'I':
      return size == 1   ? std::optional(Scalar::I8)
             : size == 2 ? std::optional(Scalar::I16)
             : size == 4 ? std::optional(Scalar::I32)
             : size == 8 ? std::optional(Scalar::I64)
                         : std::nullopt;
    case 'U':
      return size == 1   ? std::optional(Scalar::U8)
             : size == 2 ? std::optional(Scalar::U16)
             : size == 4 ? std::optional(Scalar::U32)
             : size == 8 ? std::optional(Scalar::U64)
                         : std::nullopt;
    default:
      return std::nullopt;
  }
}

PcdHeader parse_pcd_header(std::string_view text, const std::string& path) {
  PcdHeader h;
  LineReader lines(text);
  std::string_view line;
  std::vector<std::string_view> tok;
  bool have_size = false, have_type = false;
  while (lines.next(line)) {
    split_tokens(line, tok);
    if (tok.empty() || tok[0].front() == '#') continue;
    const std::string_view key = tok[0];
    const std::size_t nv = tok.size() - 1;
    if (key == "VERSION") {
      continue;
    } else if (key == "FIELDS" || key == "COLUMNS") {
      h.fields.clear();
      for (std::size_t i = 1; i < tok.size(); ++i) h.fields.push_back({std::string(tok[i])});
    } else if (key == "SIZE") {
      expect_values(path, key, nv, h.fields.size());
      for (std::size_t i = 0; i < nv; ++i) {
        const long long s = parse_count(path, key, tok[i + 1]);
        if (s != 1 && s != 2 && s != 4 && s != 8)
          fail(path, "header field 'SIZE': expected 1, 2, 4 or 8, got " + quote(tok[i + 1]));
        h.fields[i].size = int(s);
      }
      have_size = true;
    } else if (key == "TYPE") {
      expect_values(path, key, nv, h.fields.size());
      for (std::size_t i = 0; i < nv; ++i) {
        const std::string_view t = tok[i + 1];
        if (t.size() != 1 || (t[0] != 'F' && t[0] != 'I' && t[0] != 'U'))
          fail(path, "header field 'TYPE': expected F, I or U, got " + quote(t));
        h.fields[i].type = t[0];
      }
      have_type = true;
    } else if (key == "COUNT") {
      expect_values(path, key, nv, h.fields.size());
      for (std::size_t i = 0; i < nv; ++i) {
        h.fields[i].count = parse_count(path, key, tok[i + 1]);
        if (h.fields[i].count < 1 || h.fields[i].count > (1 << 20))
          fail(path, "header field 'COUNT': expected a count from 1 to 1048576, got " + quote(tok[i + 1]));
      }
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      if (nv != 1) fail(path, "header field '" + std::string(key) + "': expected one value");
      const long long v = parse_count(path, key, tok[1]);
      (key == "WIDTH" ? h.width : key == "HEIGHT" ? h.height : h.points) = v;
    } else if (key == "VIEWPOINT") {
      if (nv != 7)
        fail(path,
             "header field 'VIEWPOINT': expected 7 values (tx ty tz qw qx qy qz), got " + std::to_string(nv));
      double v[7];
      for (int i = 0; i < 7; ++i)
        if (!parse_double(tok[i + 1], v[i]) || !std::isfinite(v[i]))
          fail(path, "header field 'VIEWPOINT': expected a number, got " + quote(tok[i + 1]));
      h.viewpoint = Eigen::Vector3d(v[0], v[1], v[2]);
    } else if (key == "DATA") {
      if (nv != 1) fail(path, "header field 'DATA': expected one value");
      h.data = std::string(tok[1]);
      if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed")
        fail(path, "header field 'DATA': expected ascii, binary or binary_compressed, got " + quote(tok[1]));
      h.data_start = lines.position();
      h.data_line = lines.line_number();
      break;
    } else {
      fail(path, "header line " + std::to_string(lines.line_number()) + ": unknown keyword " + quote(key) +
                     " (is this a PCD file?)");
    }
  }
  if (h.data.empty()) fail(path, "header has no DATA line (is this a PCD file?)");
  if (h.fields.empty()) fail(path, "header has no FIELDS line");
  if (h.data != "ascii" && (!have_size || !have_type))
    fail(path, "header needs SIZE and TYPE lines for binary data");
  for (Field& f : h.fields) {
    const auto s = scalar_of(f.type, f.size);
    if (!s)
      fail(path, "field " + quote(f.name) + ": unsupported TYPE " + std::string(1, f.type) + " with SIZE " +
                     std::to_string(f.size));
    f.scalar = *s;
  }
  if (h.points < 0 && h.width < 0) fail(path, "header has neither POINTS nor WIDTH");
  if (h.height < 0) h.height = 1;
  if (h.width < 0) h.width = h.points / std::max(h.height, 1LL);
  long long wh = 0;
  if (__builtin_mul_overflow(h.width, h.height, &wh)) fail(path, "header: WIDTH x HEIGHT is too large");
  if (h.points < 0) h.points = wh;
  if (wh != h.points)
    fail(path, "header: WIDTH x HEIGHT (" + std::to_string(h.width) + " x " + std::to_string(h.height) +
                   ") does not match POINTS " + std::to_string(h.points));
  return h;
}

struct Wanted {
  int xyz[3] = {-1, -1, -1};
  int normal[3] = {-1, -1, -1};
};

Wanted find_fields(const PcdHeader& h, const std::string& path) {
  Wanted w;
  static const char* kXyz[3] = {"x", "y", "z"};
  static const char* kNormal[3] = {"normal_x", "normal_y", "normal_z"};
  for (int f = 0; f < int(h.fields.size()); ++f)
    for (int a = 0; a < 3; ++a) {
      if (h.fields[f].name == kXyz[a]) w.xyz[a] = f;
      if (h.fields[f].name == kNormal[a]) w.normal[a] = f;
    }
  for (int a = 0; a < 3; ++a) {
    if (w.xyz[a] < 0) fail(path, std::string("no '") + kXyz[a] + "' field");
    if (h.fields[w.xyz[a]].count != 1)
      fail(path, std::string("field '") + kXyz[a] + "' has COUNT " +
                     std::to_string(h.fields[w.xyz[a]].count) + " (expected 1)");
  }
  for (int a = 0; a < 3; ++a)
    if (w.normal[a] < 0 || h.fields[w.normal[a]].count != 1) {
      w.normal[0] = w.normal[1] = w.normal[2] = -1;
      break;
    }
  return w;
}

void read_ascii(std::string_view text, const PcdHeader& h, const Wanted& w, const std::string& path,
                ReadProgress& progress, std::vector<Eigen::Vector3d>& pts,
                std::vector<Eigen::Vector3d>& nrm) {
  std::vector<long long> column(h.fields.size());  // first token of each field
  long long total = 0;
  for (std::size_t f = 0; f < h.fields.size(); ++f) {
    column[f] = total;
    total += h.fields[f].count;
  }
  const bool normals = w.normal[0] >= 0;
  const std::size_t room = (text.size() - h.data_start) / std::size_t(2 * total) + 1;
  pts.reserve(std::min<std::size_t>(std::size_t(h.points), room));
  if (normals) nrm.reserve(pts.capacity());
  LineReader lines(text, h.data_start, &progress);
  std::string_view line;
  std::vector<std::string_view> tok;
  const auto value = [&](int field, long long i) {
    double v = 0;
    const std::string_view t = tok[std::size_t(column[std::size_t(field)])];
    if (!parse_double(t, v))
      fail(path, "point " + std::to_string(i + 1) + ": field " + quote(h.fields[field].name) +
                     ": expected a number, got " + quote(t));
    return v;
  };
  long long i = 0;
  while (i < h.points && lines.next(line)) {
    split_tokens(line, tok);
    if (tok.empty()) continue;
    if (tok.size() != std::size_t(total))
      fail(path, "point " + std::to_string(i + 1) + ": expected " + std::to_string(total) + " values, got " +
                     std::to_string(tok.size()));
    pts.emplace_back(value(w.xyz[0], i), value(w.xyz[1], i), value(w.xyz[2], i));
    if (normals) nrm.emplace_back(value(w.normal[0], i), value(w.normal[1], i), value(w.normal[2], i));
    ++i;
  }
  if (i < h.points)
    fail(path,
         "truncated: expected " + std::to_string(h.points) + " points, file ends after " + std::to_string(i));
  // More data than POINTS declares: a wrong header, not points to drop silently.
  while (lines.next(line)) {
    split_tokens(line, tok);
    if (!tok.empty() && tok[0].front() != '#')
      fail(path, "line " + std::to_string(h.data_line + lines.line_number()) +
                     ": more data than the header's POINTS " + std::to_string(h.points) +
                     " (WIDTH x HEIGHT) declares");
  }
}

/// Binary layouts: the value of field f for point i is at base[f] + i * stride[f] in `data`.
/// Progress: the file's bytes from `start` (the data's `bytes`), in proportion to points decoded.
void read_binary(const char* data, const PcdHeader& h, const Wanted& w, bool column_wise,
                 ReadProgress& progress, std::size_t start, std::size_t bytes,
                 std::vector<Eigen::Vector3d>& pts, std::vector<Eigen::Vector3d>& nrm) {
  const std::size_t nf = h.fields.size();
  std::vector<std::size_t> base(nf), stride(nf);
  std::size_t offset = 0, point_step = 0;
  for (const Field& f : h.fields) point_step += std::size_t(f.size) * std::size_t(f.count);
  for (std::size_t f = 0; f < nf; ++f) {
    const std::size_t bytes = std::size_t(h.fields[f].size) * std::size_t(h.fields[f].count);
    base[f] = column_wise ? offset * std::size_t(h.points) : offset;
    stride[f] = column_wise ? bytes : point_step;
    offset += bytes;
  }
  const auto get = [&](int f, std::size_t i) {
    return decode_scalar(data + base[f] + i * stride[f], h.fields[f].scalar, false);
  };
  const std::size_t n = std::size_t(h.points);
  const int passes = w.normal[0] >= 0 ? 2 : 1;
  pts.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    pts[i] = {get(w.xyz[0], i), get(w.xyz[1], i), get(w.xyz[2], i)};
    progress.step(i, n, 0, passes, start, bytes);
  }
  if (w.normal[0] >= 0) {
    nrm.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      nrm[i] = {get(w.normal[0], i), get(w.normal[1], i), get(w.normal[2], i)};
      progress.step(i, n, 1, passes, start, bytes);
    }
  }
}

}  // namespace

Cloud parse_pcd(std::string_view text, const std::string& path, const ProgressFn& progress_fn) {
  ReadProgress progress(progress_fn, text.size());
  const PcdHeader h = parse_pcd_header(text, path);
  const Wanted w = find_fields(h, path);
  std::vector<Eigen::Vector3d> pts, nrm;
  if (h.data == "ascii") {
    read_ascii(text, h, w, path, progress, pts, nrm);
  } else {
    std::size_t point_step = 0;
    for (const Field& f : h.fields) point_step += std::size_t(f.size) * std::size_t(f.count);
    const std::size_t left = text.size() - h.data_start;
    unsigned __int128 need = (unsigned __int128)point_step * (unsigned __int128)h.points;
    if (h.data == "binary") {
      if (need > left)
        fail(path, "truncated: expected " + std::to_string(h.points) + " points, file ends after " +
                       std::to_string(left / point_step));
      // PCL writes binary data exactly; a whole point more is a wrong header (binary_compressed
      // files are padded by PCL, and their uncompressed size must match POINTS exactly).
      if (left - std::size_t(need) >= point_step && point_step > 0)
        fail(path, "binary data of " + std::to_string(left) + " bytes holds at least " +
                       std::to_string(left / point_step) + " points, more than the header's POINTS " +
                       std::to_string(h.points) + " (WIDTH x HEIGHT) declares");
      read_binary(text.data() + h.data_start, h, w, false, progress, h.data_start, left, pts, nrm);
    } else {
      if (left < 8) fail(path, "truncated: binary_compressed data has no size header");
      const std::uint32_t packed =
          std::uint32_t(decode_integer(text.data() + h.data_start, Scalar::U32, false));
      const std::uint32_t unpacked =
          std::uint32_t(decode_integer(text.data() + h.data_start + 4, Scalar::U32, false));
      if (need != unpacked)
        fail(path, "binary_compressed: uncompressed size " + std::to_string(unpacked) + " does not match " +
                       std::to_string(h.points) + " points of " + std::to_string(point_step) + " bytes");
      if (packed > left - 8)
        fail(path, "truncated: binary_compressed data of " + std::to_string(packed) +
                       " bytes, file ends after " + std::to_string(left - 8));
      // LZF expands at most 264 bytes per 3 input bytes: a larger claim is corrupt.
      if (double(unpacked) > 88.0 * double(packed) + 64.0)
        fail(path, "binary_compressed: uncompressed size " + std::to_string(unpacked) +
                       " is impossible for " + std::to_string(packed) + " compressed bytes");
      std::string raw;
      if (!lzf_decompress(text.data() + h.data_start + 8, packed, raw, unpacked))
        fail(path, "binary_compressed: corrupt LZF data");
      read_binary(raw.data(), h, w, true, progress, h.data_start, left, pts, nrm);
    }
  }
  progress.finish();
  Cloud cloud = make_cloud(std::move(pts), std::move(nrm), path);
  cloud.viewpoint = h.viewpoint;
  return cloud;
}

Cloud read_pcd(const std::string& path, const ProgressFn& progress) {
  return parse_pcd(read_file(path), path, progress);
}

}  // namespace graspmap::io
