#include "graspmap/file_hash.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "graspmap/error.hpp"
#include "io/file_type.hpp"

namespace graspmap {

std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t state) {
  for (const char c : bytes) {
    state ^= static_cast<unsigned char>(c);
    state *= kFnv1a64Prime;
  }
  return state;
}

std::string hex16(std::uint64_t value) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(value));
  return buf;
}

std::string file_fnv1a64(const std::string& path) {
  struct stat st {};  // a device or FIFO would never end (or never start)
  if (::stat(path.c_str(), &st) != 0) throw Error(path + ": cannot read: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw Error(path + ": cannot read: it is " + io::file_type_name(st.st_mode) + ", not a regular file");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw Error(path + ": cannot read: " + std::strerror(errno));
  std::vector<char> buf(1 << 16);
  std::uint64_t h = kFnv1a64Offset;
  for (;;) {
    const std::size_t n = std::fread(buf.data(), 1, buf.size(), f);
    h = fnv1a64(std::string_view(buf.data(), n), h);
    if (n < buf.size()) {
      const bool failed = std::ferror(f) != 0;
      const int err = errno;
      std::fclose(f);
      if (failed) throw Error(path + ": cannot read: " + std::strerror(err));
      break;
    }
  }
  return hex16(h);
}

}  // namespace graspmap
