// PLY reader (ascii, binary_little_endian, binary_big_endian): vertices with optional normals,
// and faces ("list <count type> <index type> vertex_indices|vertex_index"). Other properties
// and elements are skipped.
#include <algorithm>
#include <cmath>
#include <optional>

#include "graspmap/error.hpp"
#include "io/file_formats.hpp"
#include "io/io_util.hpp"

namespace graspmap::io {
namespace {

enum class Format { Ascii, BinaryLE, BinaryBE };

struct Property {
  std::string name;
  Scalar type = Scalar::F32;
  bool is_list = false;
  Scalar count_type = Scalar::U8;
};

struct Element {
  std::string name;
  long long count = 0;
  std::vector<Property> props;
  int find(std::string_view n) const {
    for (int i = 0; i < int(props.size()); ++i)
      if (props[i].name == n) return i;
    return -1;
  }
};

struct PlyHeader {
  Format format = Format::Ascii;
  std::vector<Element> elements;
  std::size_t body_start = 0;
};

std::optional<Scalar> scalar_named(std::string_view t) {
  if (t == "char" || t == "int8") return Scalar::I8;
  if (t == "uchar" || t == "uint8") return Scalar::U8;
  if (t == "short" || t == "int16") return Scalar::I16;
  if (t == "ushort" || t == "uint16") return Scalar::U16;
  if (t == "int" || t == "int32") return Scalar::I32;
  if (t == "uint" || t == "uint32") return Scalar::U32;
  if (t == "int64" || t == "long") return Scalar::I64;
  if (t == "uint64" || t == "ulong") return Scalar::U64;
  if (t == "float" || t == "float32") return Scalar::F32;
  if (t == "double" || t == "float64") return Scalar::F64;
  return std::nullopt;
}

PlyHeader parse_ply_header(std::string_view text, const std::string& path) {
  PlyHeader h;
  LineReader lines(text);
  std::string_view line;
  std::vector<std::string_view> tok;
  if (!lines.next(line) || line != "ply") fail(path, "not a PLY file (first line is not 'ply')");
  bool have_format = false;
  const auto at = [&] { return "header line " + std::to_string(lines.line_number()) + ": "; };
  const auto type_of = [&](std::string_view t) {
    const auto s = scalar_named(t);
    if (!s) fail(path, at() + "unknown property type " + quote(t));
    return *s;
  };
  while (lines.next(line)) {
    split_tokens(line, tok);
    if (tok.empty() || tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "end_header") {
      if (!have_format) fail(path, "header has no 'format' line");
      h.body_start = lines.position();
      return h;
    }
    if (tok[0] == "format") {
      if (tok.size() < 2) fail(path, at() + "format line has no format");
      if (tok[1] == "ascii")
        h.format = Format::Ascii;
      else if (tok[1] == "binary_little_endian")
        h.format = Format::BinaryLE;
      else if (tok[1] == "binary_big_endian")
        h.format = Format::BinaryBE;
      else
        fail(path, at() + "unknown format " + quote(tok[1]));
      have_format = true;
    } else if (tok[0] == "element") {
      long long n = 0;
      if (tok.size() != 3 || !parse_int(tok[2], n) || n < 0)
        fail(path, at() + "expected 'element <name> <non-negative count>', got " + quote(line));
      h.elements.push_back({std::string(tok[1]), n, {}});
    } else if (tok[0] == "property") {
      if (h.elements.empty()) fail(path, at() + "property before any element");
      Property p;
      if (tok.size() == 5 && tok[1] == "list") {
        p.is_list = true;
        p.count_type = type_of(tok[2]);
        p.type = type_of(tok[3]);
        p.name = std::string(tok[4]);
      } else if (tok.size() == 3) {
        p.type = type_of(tok[1]);
        p.name = std::string(tok[2]);
      } else {
        fail(path, at() + "malformed property line " + quote(line));
      }
      h.elements.back().props.push_back(p);
    } else {
      fail(path, at() + "unknown keyword " + quote(tok[0]));
    }
  }
  fail(path, "header has no end_header line");
}

/// Sequential access to the values of the body, ascii tokens or binary scalars.
class Body {
 public:
  Body(std::string_view text, const PlyHeader& h, const std::string& path)
      : text_(text), pos_(h.body_start), format_(h.format), path_(path) {}
  const std::string* element = nullptr;  // where we are, for messages
  long long row = 0;

  /// False at the end of the data.
  bool value(Scalar type, double& v) {
    if (format_ == Format::Ascii) {
      std::string_view t;
      if (!token(t)) return false;
      if (!parse_double(t, v)) error("expected a number, got " + quote(t));
      return true;
    }
    const std::size_t n = std::size_t(scalar_size(type));
    if (text_.size() - pos_ < n) return false;
    v = decode_scalar(text_.data() + pos_, type, format_ == Format::BinaryBE);
    pos_ += n;
    return true;
  }
  bool integer(Scalar type, long long& v) {
    if (format_ == Format::Ascii) {
      std::string_view t;
      if (!token(t)) return false;
      if (!parse_int(t, v)) error("expected an integer, got " + quote(t));
      return true;
    }
    const std::size_t n = std::size_t(scalar_size(type));
    if (text_.size() - pos_ < n) return false;
    v = decode_integer(text_.data() + pos_, type, format_ == Format::BinaryBE);
    pos_ += n;
    return true;
  }
  /// Skips `count` values of `type`; false at the end of the data.
  bool skip(Scalar type, long long count) {
    if (format_ != Format::Ascii) {
      const unsigned __int128 bytes = (unsigned __int128)count * unsigned(scalar_size(type));
      if (bytes > text_.size() - pos_) return false;
      pos_ += std::size_t(bytes);
      return true;
    }
    std::string_view t;
    for (long long i = 0; i < count; ++i)
      if (!token(t)) return false;
    return true;
  }
  std::size_t bytes_left() const { return text_.size() - pos_; }
  [[noreturn]] void error(const std::string& what) const {
    fail(path_, (element ? *element : std::string("element")) + " " + std::to_string(row) + ": " + what);
  }

 private:
  bool token(std::string_view& t) {
    const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
    while (pos_ < text_.size() && space(text_[pos_])) ++pos_;
    if (pos_ >= text_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !space(text_[pos_])) ++pos_;
    t = text_.substr(start, pos_ - start);
    return true;
  }
  std::string_view text_;
  std::size_t pos_;
  Format format_;
  const std::string& path_;
};

std::string plural(const std::string& name) {
  if (name == "vertex") return "vertices";
  if (name == "face") return "faces";
  return "rows of element '" + name + "'";
}

struct PlyData {
  std::vector<Eigen::Vector3d> points, normals;
  std::vector<Eigen::Vector3i> faces;
};

/// Reads one row of `e`: scalar values into `scalars` (by property index), the entries of
/// list property `list_prop` into `list`; other lists are skipped. False at the end of data.
bool read_row(Body& body, const Element& e, std::vector<double>& scalars, int list_prop,
              std::vector<long long>& list) {
  for (int k = 0; k < int(e.props.size()); ++k) {
    const Property& p = e.props[std::size_t(k)];
    if (!p.is_list) {
      if (!body.value(p.type, scalars[std::size_t(k)])) return false;
      continue;
    }
    long long n = 0;
    if (!body.integer(p.count_type, n)) return false;
    if (n < 0) body.error("negative list length " + std::to_string(n));
    if (k != list_prop) {
      if (!body.skip(p.type, n)) return false;
      continue;
    }
    list.clear();
    for (long long i = 0; i < n; ++i) {
      long long v = 0;
      if (!body.integer(p.type, v)) return false;
      list.push_back(v);
    }
  }
  return true;
}

PlyData parse_ply(std::string_view text, const std::string& path, bool want_faces,
                  const ProgressFn& progress_fn) {
  ReadProgress progress(progress_fn, text.size());
  const PlyHeader h = parse_ply_header(text, path);
  Body body(text, h, path);
  PlyData out;
  bool have_vertices = false, have_faces = false;
  std::vector<double> scalars;
  std::vector<long long> list;
  for (const Element& e : h.elements) {
    if (have_vertices && (!want_faces || have_faces)) break;
    const bool is_vertex = e.name == "vertex" && !have_vertices;
    const bool is_face = want_faces && e.name == "face" && !have_faces;
    int xyz[3] = {-1, -1, -1}, nrm[3] = {-1, -1, -1}, list_prop = -1;
    if (is_vertex) {
      static const char* kXyz[3] = {"x", "y", "z"};
      static const char* kN[3] = {"nx", "ny", "nz"};
      static const char* kN2[3] = {"normal_x", "normal_y", "normal_z"};
      bool normals = true;
      for (int a = 0; a < 3; ++a) {
        xyz[a] = e.find(kXyz[a]);
        if (xyz[a] < 0 || e.props[std::size_t(xyz[a])].is_list)
          fail(path, std::string("element 'vertex' has no scalar property '") + kXyz[a] + "'");
        nrm[a] = e.find(kN[a]) >= 0 ? e.find(kN[a]) : e.find(kN2[a]);
        normals = normals && nrm[a] >= 0 && !e.props[std::size_t(nrm[a])].is_list;
      }
      if (!normals) nrm[0] = -1;
      const std::size_t room = body.bytes_left() / 2 + 1;  // no row takes fewer than 2 bytes
      out.points.reserve(std::min(std::size_t(e.count), room));
      if (normals) out.normals.reserve(out.points.capacity());
    } else if (is_face) {
      list_prop = e.find("vertex_indices") >= 0 ? e.find("vertex_indices") : e.find("vertex_index");
      if (list_prop < 0 || !e.props[std::size_t(list_prop)].is_list)
        fail(path, "element 'face' has no list property 'vertex_indices'");
    }
    if (e.props.empty()) continue;  // rows without properties take no bytes
    scalars.assign(e.props.size(), 0.0);
    for (long long r = 0; r < e.count; ++r) {
      if (progress.due()) progress.report(text.size() - body.bytes_left());
      body.element = &e.name;
      body.row = r;
      if (!read_row(body, e, scalars, list_prop, list))
        fail(path, "truncated: expected " + std::to_string(e.count) + " " + plural(e.name) +
                       ", file ends after " + std::to_string(r));
      if (is_vertex) {
        out.points.emplace_back(scalars[std::size_t(xyz[0])], scalars[std::size_t(xyz[1])],
                                scalars[std::size_t(xyz[2])]);
        if (nrm[0] >= 0)
          out.normals.emplace_back(scalars[std::size_t(nrm[0])], scalars[std::size_t(nrm[1])],
                                   scalars[std::size_t(nrm[2])]);
      } else if (is_face) {
        if (list.size() < 3) continue;  // degenerate polygon: nothing to sample
        for (std::size_t i = 0; i < list.size(); ++i)
          if (list[i] < 0 || list[i] >= (long long)out.points.size())
            fail(path, "face " + std::to_string(r) + ": vertex index " + std::to_string(list[i]) +
                           " out of range (" + std::to_string(out.points.size()) + " vertices)");
        append_fan(list, out.faces);
      }
    }
    have_vertices = have_vertices || is_vertex;
    have_faces = have_faces || is_face;
  }
  if (!have_vertices) fail(path, "no 'vertex' element");
  progress.finish();
  return out;
}

}  // namespace

Cloud parse_ply_cloud(std::string_view text, const std::string& path, const ProgressFn& progress) {
  PlyData d = parse_ply(text, path, false, progress);
  return make_cloud(std::move(d.points), std::move(d.normals), path);
}

Mesh parse_ply_mesh(std::string_view text, const std::string& path, const ProgressFn& progress) {
  PlyData d = parse_ply(text, path, true, progress);
  Mesh m;
  m.vertices = std::move(d.points);
  m.faces = std::move(d.faces);
  return m;
}

bool ply_text_has_faces(std::string_view head, const std::string& path) {
  try {
    const PlyHeader h = parse_ply_header(head, path);
    for (const Element& e : h.elements)
      if (e.name == "face" && e.count > 0) return true;
  } catch (const Error&) {
  }
  return false;
}

Cloud read_ply_cloud(const std::string& path, const ProgressFn& progress) {
  return parse_ply_cloud(read_file(path), path, progress);
}
Mesh read_ply_mesh(const std::string& path, const ProgressFn& progress) {
  return parse_ply_mesh(read_file(path), path, progress);
}

bool ply_has_faces(const std::string& path) {
  return ply_text_has_faces(read_file_prefix(path, 1 << 20), path);
}

}  // namespace graspmap::io
