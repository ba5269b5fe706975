#pragma once
// Helpers shared by the test files: temporary directories with files, binary encoding,
// the shared real-data folder, and checking graspmap::Error messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <system_error>
#include <vector>

#include "graspmap/error.hpp"

namespace graspmap::test {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Bit for bit (NaN equals NaN): for plain values such as MeasureValues.
template <class T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

/// A fresh directory under the system temp dir, removed with everything in it at the end.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "graspmap_test_XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// Full path of `name` inside the directory (not created).
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  /// Names of the entries in the folder, sorted.
  std::vector<std::string> entries() const { return entries_of(path_); }
  static std::vector<std::string> entries_of(const std::filesystem::path& p) {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(p)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
  /// Writes `bytes` to `name` and returns its full path.
  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string p = file(name);
    std::ofstream out(p, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    if (!out) throw std::runtime_error("cannot write " + p);
    return p;
  }

 private:
  std::filesystem::path path_;
};

/// Appends the bytes of `value` in little- or big-endian order.
template <class T>
void append_bytes(std::string& out, T value, bool big_endian = false) {
  char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(T));
  out.append(b, sizeof(T));
}

/// The real-data folder ../shared/data (relative to the project root).
inline std::filesystem::path shared_data() { return GRASPMAP_SHARED_DATA; }

/// A gripper file shipped in grippers/, e.g. shipped_gripper("robotiq-2f85").
inline std::string shipped_gripper(const std::string& name) {
  return std::string(GRASPMAP_SOURCE_DIR) + "/grippers/" + name + ".yaml";
}

/// The message of the graspmap::Error thrown by f(); records a failure (and returns "")
/// when f throws nothing or something else.
template <class F>
std::string error_message(F&& f) {
  try {
    f();
  } catch (const graspmap::Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected graspmap::Error, got another exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected graspmap::Error, nothing was thrown";
  return "";
}

}  // namespace graspmap::test

/// Expects `stmt` to throw graspmap::Error with a one-line message containing each string.
#define EXPECT_GRASPMAP_ERROR(stmt, ...)                                                             \
  do {                                                                                               \
    const std::string msg_ = ::graspmap::test::error_message([&] { (void)(stmt); });                 \
    for (const char* part_ : {__VA_ARGS__})                                                          \
      EXPECT_NE(msg_.find(part_), std::string::npos) << "message: " << msg_ << "\nlacks: " << part_; \
    EXPECT_EQ(msg_.find('\n'), std::string::npos) << "message is not one line: " << msg_;            \
  } while (0)
