// Input files: regular files only, checked before reading (include/graspmap/input_file.hpp).
#include "graspmap/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "graspmap/error.hpp"
#include "io/file_type.hpp"

namespace graspmap {
namespace {

[[noreturn]] void cannot_open(const std::string& path, const std::string& reason) {
  throw Error("cannot open '" + path + "': " + reason);
}

void require_regular(const std::string& path, const struct stat& st) {
  if (!S_ISREG(st.st_mode))
    cannot_open(path, std::string("it is ") + io::file_type_name(st.st_mode) + ", not a regular file");
}

}  // namespace

void check_input_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) cannot_open(path, std::strerror(errno));
  require_regular(path, st);
}

std::string read_input_file(const std::string& path, std::size_t max_bytes) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; the check below refuses it anyway.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) cannot_open(path, std::strerror(errno));
  struct stat st {};
  std::string data;
  try {
    if (::fstat(fd, &st) != 0) cannot_open(path, std::strerror(errno));
    require_regular(path, st);
    data.reserve(std::min(std::size_t(st.st_size), max_bytes));
    char buf[1 << 16];
    while (data.size() < max_bytes) {
      const ssize_t n = ::read(fd, buf, std::min(sizeof buf, max_bytes - data.size()));
      if (n == 0) break;
      if (n < 0) {
        if (errno == EINTR) continue;
        throw Error("cannot read '" + path + "': " + std::strerror(errno));
      }
      data.append(buf, std::size_t(n));
    }
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  return data;
}

}  // namespace graspmap
