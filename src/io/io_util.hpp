#pragma once
// Small helpers shared by the file readers: whole-file reading, one-line error messages,
// locale-independent number parsing, line/token splitting and binary scalar decoding.
// Private to the library.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/messages.hpp"
#include "common/progress.hpp"
#include "graspmap/cloud.hpp"

namespace graspmap::io {

using detail::fail;
using detail::quote;

/// The whole file as bytes. Throws "cannot open '<path>': <reason>".
std::string read_file(const std::string& path);
/// At most `max_bytes` from the start of the file; empty if it cannot be opened.
std::string read_file_prefix(const std::string& path, std::size_t max_bytes);

/// Lower-case extension including the dot (".pcd"), or "" when there is none.
std::string extension_of(const std::string& path);

/// Locale-independent parsing of a whole token (leading '+' allowed; "nan", "inf" accepted).
bool parse_double(std::string_view token, double& value);
bool parse_int(std::string_view token, long long& value);

/// A reader's progress: ProgressStage::Reading, bytes parsed of the whole file's `bytes`. step() is
/// cheap (a counter); the callback sees the position every 65536 steps and at finish().
class ReadProgress {
 public:
  ReadProgress(const ProgressFn& fn, std::size_t bytes)
      : progress_(fn, ProgressStage::Reading, std::int64_t(bytes)) {}
  /// One item (a line, a point, a triangle) parsed, ending at byte `position`.
  void step(std::size_t position) {
    if (due()) report(position);
  }
  /// Counts one item; true every 65536th: then report() the position (when computing it costs).
  bool due() { return (++items_ & 0xffff) == 0; }
  /// Reports `position` bytes parsed; throws graspmap::Cancelled when the callback refused.
  void report(std::size_t position) { progress_.advance_to(std::int64_t(position)); }
  /// Reports a binary reader's item i of n, in pass `pass` of `passes` over the `bytes` from `start`.
  void step(std::size_t i, std::size_t n, int pass, int passes, std::size_t start, std::size_t bytes) {
    if (due()) report(start + std::size_t(double(bytes) * (double(pass) + double(i) / double(n)) / passes));
  }
  void finish() { progress_.finish(); }

 private:
  detail::Progress progress_;
  std::size_t items_ = 0;
};

/// Iterates over the lines of a text ('\n' or "\r\n" endings), with 1-based line numbers; steps
/// `progress` (when given) once per line.
class LineReader {
 public:
  explicit LineReader(std::string_view text, std::size_t start = 0, ReadProgress* progress = nullptr)
      : text_(text), pos_(start), progress_(progress) {}
  /// The next line without its ending; false at the end of the text.
  bool next(std::string_view& line);
  std::size_t line_number() const { return line_; }
  /// Offset of the first byte after the last line returned.
  std::size_t position() const { return pos_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0, line_ = 0;
  ReadProgress* progress_ = nullptr;
};

/// Splits on spaces/tabs (and on commas when `commas`), dropping empty tokens.
void split_tokens(std::string_view line, std::vector<std::string_view>& out, bool commas = false);
/// The line with a trailing '#' comment removed.
std::string_view strip_comment(std::string_view line);

/// Binary scalar types of PCD, PLY and STL files.
enum class Scalar { I8, U8, I16, U16, I32, U32, I64, U64, F32, F64 };
int scalar_size(Scalar type);
/// Decodes one scalar stored at `p` (little-endian unless `big_endian`).
double decode_scalar(const char* p, Scalar type, bool big_endian);
/// As decode_scalar, for integer types exactly (list counts and indices).
long long decode_integer(const char* p, Scalar type, bool big_endian);

/// Appends a polygon's fan triangulation (v0, vi, vi+1) to `faces`; fewer than 3 vertices add
/// nothing. Shared by every mesh reader.
template <class Index>
void append_fan(const std::vector<Index>& polygon, std::vector<Eigen::Vector3i>& faces) {
  for (std::size_t i = 1; i + 1 < polygon.size(); ++i)
    faces.emplace_back(int(polygon[0]), int(polygon[i]), int(polygon[i + 1]));
}

}  // namespace graspmap::io
