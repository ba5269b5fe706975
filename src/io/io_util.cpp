#include "io/io_util.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>

#include "graspmap/error.hpp"
#include "graspmap/input_file.hpp"

namespace graspmap::io {

std::string read_file(const std::string& path) { return read_input_file(path); }

std::string read_file_prefix(const std::string& path, std::size_t max_bytes) {
  try {
    return read_input_file(path, max_bytes);
  } catch (const Error&) {
    return {};
  }
}

std::string extension_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

bool parse_double(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size();
}

bool parse_int(std::string_view token, long long& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size();
}

bool LineReader::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  const std::size_t end = text_.find('\n', pos_);
  line = text_.substr(pos_, end == std::string_view::npos ? std::string_view::npos : end - pos_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos_ = end == std::string_view::npos ? text_.size() : end + 1;
  ++line_;
  if (progress_) progress_->step(pos_);
  return true;
}

void split_tokens(std::string_view line, std::vector<std::string_view>& out, bool commas) {
  out.clear();
  std::size_t i = 0;
  const auto is_sep = [commas](char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v' || (commas && c == ',');
  };
  while (i < line.size()) {
    while (i < line.size() && is_sep(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_sep(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
}

std::string_view strip_comment(std::string_view line) {
  const std::size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

int scalar_size(Scalar type) {
  switch (type) {
    case Scalar::I8:
    case Scalar::U8:
      return 1;
    case Scalar::I16:
    case Scalar::U16:
      return 2;
    case Scalar::I32:
    case Scalar::U32:
    case Scalar::F32:
      return 4;
    case Scalar::I64:
    case Scalar::U64:
    case Scalar::F64:
      return 8;
  }
  return 1;
}

namespace {
template <class T>
T load(const char* p, bool big_endian) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, p, sizeof(T));
  const bool swap = big_endian != (std::endian::native == std::endian::big);
  if (swap) std::reverse(bytes, bytes + sizeof(T));
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}
}  // namespace

double decode_scalar(const char* p, Scalar type, bool big_endian) {
  switch (type) {
    case Scalar::F32:
      return load<float>(p, big_endian);
    case Scalar::F64:
      return load<double>(p, big_endian);
    case Scalar::U64:
      return double(load<std::uint64_t>(p, big_endian));
    default:
      return double(decode_integer(p, type, big_endian));
  }
}

long long decode_integer(const char* p, Scalar type, bool big_endian) {
  switch (type) {
    case Scalar::I8:
      return load<std::int8_t>(p, big_endian);
    case Scalar::U8:
      return load<std::uint8_t>(p, big_endian);
    case Scalar::I16:
      return load<std::int16_t>(p, big_endian);
    case Scalar::U16:
      return load<std::uint16_t>(p, big_endian);
    case Scalar::I32:
      return load<std::int32_t>(p, big_endian);
    case Scalar::U32:
      return load<std::uint32_t>(p, big_endian);
    case Scalar::I64:
      return load<std::int64_t>(p, big_endian);
    case Scalar::U64: {
      const std::uint64_t v = load<std::uint64_t>(p, big_endian);
      return v > std::uint64_t(INT64_MAX) ? -1 : (long long)v;  // out of any valid range
    }
    case Scalar::F32: {
      const double v = load<float>(p, big_endian);
      return std::isfinite(v) && std::fabs(v) < 9e18 ? (long long)v : -1;
    }
    case Scalar::F64: {
      const double v = load<double>(p, big_endian);
      return std::isfinite(v) && std::fabs(v) < 9e18 ? (long long)v : -1;
    }
  }
  return -1;
}

}  // namespace graspmap::io
