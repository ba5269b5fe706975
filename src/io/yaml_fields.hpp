#pragma once
// Private helpers of the YAML readers (gripper and design files): messages that stay on one line,
// numbers as YAML writes them, and a map reader that refuses unknown or duplicate keys and names
// the full key path and line in its errors ("<source>: field 'pad.width': must be > 0, got -0.01
// (line 12)").
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <algorithm>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "graspmap/error.hpp"

namespace graspmap::yaml_fields {

/// m: a length above this is a typo (mm for m...).
inline constexpr double kMaxLength = 1.0;

/// Shortest text that reads back as the same double ("0.085", "nan", "inf").
std::string format_number(double v);
/// The vector as "[x, y, z]".
std::string format_vector(const Eigen::Vector3d& v);
/// Keeps error messages on one line, and short (60 characters at most).
std::string one_line(std::string s);
/// Text from the file as it appears in a message: control characters escaped as \xNN.
std::string printable(const std::string& s);
/// "got ..." part of a type error: "'text'", "a list", "a map", "an empty value".
std::string describe(const YAML::Node& node);
/// Parses a YAML scalar as a double (plain decimal/scientific notation and YAML's .inf/.nan).
std::optional<double> scalar_to_double(std::string s);

/// Error reporting for one file: "<source>: <message> (line N)".
class Reporter {
 public:
  /// `what` names the top-level map in messages ("gripper fields", "design fields").
  explicit Reporter(std::string source, std::string what = "fields")
      : source_(std::move(source)), what_(std::move(what)) {}
  const std::string& source() const { return source_; }
  const std::string& what() const { return what_; }

  [[noreturn]] void fail(const std::string& message, const YAML::Node& at) const {
    std::string line;
    if (at.IsDefined()) {
      const YAML::Mark mark = at.Mark();
      if (mark.line >= 0) line = " (line " + std::to_string(mark.line + 1) + ")";
    }
    throw Error(source_ + ": " + message + line);
  }
  [[noreturn]] void fail(const std::string& message) const { throw Error(source_ + ": " + message); }

  [[noreturn]] void field(const std::string& path, const std::string& message, const YAML::Node& at) const {
    fail("field '" + path + "': " + message, at);
  }

 private:
  std::string source_;
  std::string what_;
};

/// A YAML map whose keys are checked against the allowed ones (unknown and duplicate keys are
/// errors; `list_allowed`: the message lists the allowed keys), with typed accessors that name
/// the full key path in their errors.
class Fields {
 public:
  Fields(const Reporter& rep, const YAML::Node& node, std::string path,
         const std::vector<std::string_view>& allowed,
         const std::vector<std::string_view>& other_kinds_keys = {}, std::string_view hint = {},
         bool list_allowed = false)
      : rep_(rep), node_(node), path_(std::move(path)) {
    if (!node.IsMap()) {
      if (path_.empty())
        rep_.fail("expected a map of " + rep_.what() + " at the top level, got " + describe(node), node);
      rep_.field(path_, "expected a map, got " + describe(node), node);
    }
    std::set<std::string> seen;
    for (const auto& kv : node) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : describe(kv.first);
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string msg = "unknown key '" + printable(join(key)) + "'";
        if (std::find(other_kinds_keys.begin(), other_kinds_keys.end(), key) != other_kinds_keys.end())
          msg += " " + std::string(hint);
        if (list_allowed) {
          msg += " (expected ";
          for (std::size_t i = 0; i < allowed.size(); ++i) msg += (i ? ", " : "") + std::string(allowed[i]);
          msg += ")";
        }
        rep_.fail(msg, kv.first);
      }
      if (!seen.insert(key).second) rep_.fail("duplicate key '" + printable(join(key)) + "'", kv.first);
      values_.emplace_back(key, kv.second);
    }
  }

  const std::string& path() const { return path_; }
  std::string join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const YAML::Node& node() const { return node_; }

  bool has(const std::string& key) const { return find(key) != nullptr; }
  /// The keys and values in the file's order.
  const std::vector<std::pair<std::string, YAML::Node>>& entries() const { return values_; }

  /// The value of a key that must be present.
  const YAML::Node& required(const std::string& key) const {
    const YAML::Node* v = find(key);
    if (!v) rep_.fail("missing required field '" + join(key) + "'", node_);
    return *v;
  }

  double number(const std::string& key) const { return to_number(join(key), required(key)); }
  std::optional<double> optional_number(const std::string& key) const {
    const YAML::Node* v = find(key);
    if (!v) return std::nullopt;
    return to_number(join(key), *v);
  }

  /// A dimension: finite, > 0 (or >= 0 when allow_zero), and at most kMaxLength metres.
  double length(const std::string& key, bool allow_zero = false) const {
    return check_length(join(key), number(key), required(key), allow_zero);
  }
  std::optional<double> optional_length(const std::string& key, bool allow_zero = false) const {
    auto v = optional_number(key);
    if (!v) return std::nullopt;
    return check_length(join(key), *v, *find(key), allow_zero);
  }

  std::string string(const std::string& key) const { return to_string(join(key), required(key)); }
  std::optional<std::string> optional_string(const std::string& key) const {
    const YAML::Node* v = find(key);
    if (!v) return std::nullopt;
    return to_string(join(key), *v);
  }

  double to_number(const std::string& path, const YAML::Node& v) const {
    std::optional<double> d;
    if (v.IsScalar()) d = scalar_to_double(v.Scalar());
    if (!d) rep_.field(path, "expected a number, got " + describe(v), v);
    if (!std::isfinite(*d)) rep_.field(path, "must be a finite number, got " + format_number(*d), v);
    return *d;
  }

  double check_length(const std::string& path, double d, const YAML::Node& v, bool allow_zero) const {
    if (allow_zero ? d < 0 : d <= 0)
      rep_.field(path, std::string(allow_zero ? "must be >= 0" : "must be > 0") + ", got " + format_number(d),
                 v);
    if (d > kMaxLength)
      rep_.field(
          path,
          "must be <= " + format_number(kMaxLength) + " m (lengths are in metres), got " + format_number(d),
          v);
    return d;
  }

  std::string to_string(const std::string& path, const YAML::Node& v) const {
    if (!v.IsScalar()) rep_.field(path, "expected a string, got " + describe(v), v);
    return v.Scalar();
  }

 private:
  const YAML::Node* find(const std::string& key) const {
    for (const auto& [k, v] : values_)
      if (k == key) return &v;
    return nullptr;
  }

  const Reporter& rep_;
  YAML::Node node_;
  std::string path_;
  std::vector<std::pair<std::string, YAML::Node>> values_;
};

/// YAML::Load, with a syntax error reported through `rep` ("YAML syntax error at line L, column C: ...").
YAML::Node load_yaml(const std::string& text, const Reporter& rep);

}  // namespace graspmap::yaml_fields
