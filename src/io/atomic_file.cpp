#include "graspmap/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>

#include "graspmap/error.hpp"
#include "io/output_policy.hpp"

namespace graspmap {
namespace {

using io::folder_of;

std::string random_suffix() {
  static std::atomic<std::uint64_t> counter{0};
  std::uint64_t seed = std::uint64_t(std::chrono::steady_clock::now().time_since_epoch().count());
  seed ^= counter.fetch_add(1) * 0x9E3779B97F4A7C15ull;
  try {
    std::random_device rd;
    seed ^= (std::uint64_t(rd()) << 32) ^ rd();
  } catch (...) {
    // No entropy source: time and counter are enough to avoid collisions within a host.
  }
  std::mt19937_64 rng(seed);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(rng()));
  return buf;
}

bool fsync_path(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

}  // namespace

AtomicFile::AtomicFile(std::string final_path) : final_path_(std::move(final_path)) {
  if (final_path_.empty()) throw Error("output path is empty");
  target_path_ = io::resolve_output_target(final_path_);
  io::check_output_target(final_path_, target_path_);
  io::sweep_stale_temporaries(target_path_);
  temp_path_ = target_path_ + ".tmp-" + std::to_string(::getpid()) + "-" + random_suffix();
  slot_ = io::register_temporary(temp_path_);
}

AtomicFile::~AtomicFile() {
  if (!committed_) discard();
}

void AtomicFile::discard() noexcept {
  if (committed_ || discarded_) return;
  discarded_ = true;
  ::unlink(temp_path_.c_str());  // ENOENT (never created) is fine
  io::unregister_temporary(slot_);
}

void AtomicFile::commit() {
  if (committed_) throw Error(final_path_ + ": cannot replace: already committed");
  if (discarded_) throw Error(final_path_ + ": cannot replace: the temporary file was discarded");
  struct stat st {};
  if (::stat(temp_path_.c_str(), &st) != 0) {
    const std::string reason = std::strerror(errno);
    discard();
    throw Error(final_path_ + ": cannot replace: temporary file '" + temp_path_ + "': " + reason);
  }
  try {  // the target may have changed since the constructor checked it
    io::check_output_target(final_path_, target_path_);
  } catch (const Error&) {
    discard();
    throw;
  }
  const int mode = io::existing_mode(target_path_);
  if (mode >= 0 && ::chmod(temp_path_.c_str(), mode_t(mode)) != 0) {
    const std::string reason = std::strerror(errno);
    discard();
    throw Error(final_path_ + ": cannot replace: setting the permissions of '" + temp_path_ + "': " + reason);
  }
  if (!fsync_path(temp_path_, O_RDONLY)) {
    const std::string reason = std::strerror(errno);
    discard();
    throw Error(final_path_ + ": cannot replace: flushing '" + temp_path_ + "': " + reason);
  }
  if (::rename(temp_path_.c_str(), target_path_.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    discard();
    throw Error(final_path_ + ": cannot replace: " + reason);
  }
  committed_ = true;
  io::unregister_temporary(slot_);
  fsync_path(folder_of(target_path_), O_RDONLY | O_DIRECTORY);  // best effort: persist the rename
}

void AtomicFile::write(std::string_view contents) {
  // An existing target's bits from the start (never more open than it was), else 0666 less umask.
  const int mode = io::existing_mode(target_path_);
  const int fd = ::open(temp_path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode >= 0 ? 0600 : 0666);
  if (fd < 0) throw Error(final_path_ + ": cannot write: " + std::strerror(errno));
  if (mode >= 0) ::fchmod(fd, mode_t(mode));  // commit() sets them again, and reports a failure
  const char* p = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      ::close(fd);
      discard();
      throw Error(final_path_ + ": cannot write: " + reason);
    }
    p += n;
    left -= std::size_t(n);
  }
  if (::close(fd) != 0) {
    const std::string reason = std::strerror(errno);
    discard();
    throw Error(final_path_ + ": cannot write: " + reason);
  }
}

void write_file_atomically(const std::string& path, std::string_view contents) {
  AtomicFile out(path);
  out.write(contents);
  out.commit();
}

}  // namespace graspmap
