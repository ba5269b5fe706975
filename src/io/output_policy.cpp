// The output policy behind AtomicFile: targets, protected inputs, live and stale temporaries,
// signal handlers (docs/map-format.md, "Guarantees").
#include "io/output_policy.hpp"

#include <dirent.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <vector>

#include "graspmap/atomic_file.hpp"
#include "graspmap/error.hpp"
#include "io/file_type.hpp"

namespace graspmap {
namespace io {
namespace {

[[noreturn]] void refuse(const std::string& path, const std::string& why) {
  throw Error(path + ": cannot write: " + why);
}

// ---- protected inputs ------------------------------------------------------------------------

struct Input {
  std::string path;      ///< as given, for messages
  std::string absolute;  ///< as registered: judged again at each check (an inode may be reused)
};

std::mutex& inputs_mutex() {
  static std::mutex m;
  return m;
}
std::vector<Input>& inputs() {
  static std::vector<Input> v;
  return v;
}

// ---- live temporaries (read by the signal handler: fixed storage, lock-free states) ----------

constexpr int kSlots = 64;
constexpr std::size_t kMaxPath = 4096;
enum SlotState : int { kFree = 0, kFilling = 1, kLive = 2, kRemoving = 3 };
std::array<std::atomic<int>, kSlots> g_state{};
char g_paths[kSlots][kMaxPath];
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free atomics");

void remove_live_temporaries() noexcept {  // async-signal-safe: atomics and unlink only
  for (int i = 0; i < kSlots; ++i) {
    int live = kLive;
    if (g_state[std::size_t(i)].compare_exchange_strong(live, kRemoving)) ::unlink(g_paths[i]);
  }
}

extern "C" void on_terminating_signal(int sig) {
  const int saved = errno;
  remove_live_temporaries();
  errno = saved;
  ::raise(sig);  // SA_RESETHAND restored the default action: the process ends by `sig`
}

bool is_stale_name(const char* name, const std::string& prefix, pid_t& pid) {
  if (std::strncmp(name, prefix.c_str(), prefix.size()) != 0) return false;
  const char* p = name + prefix.size();
  long long value = 0;
  int digits = 0;
  for (; *p >= '0' && *p <= '9' && digits < 10; ++p, ++digits) value = value * 10 + (*p - '0');
  if (digits == 0 || *p++ != '-') return false;
  int hex = 0;
  for (; (*p >= '0' && *p <= '9') || (*p >= 'a' && *p <= 'f'); ++p) ++hex;
  if (hex != 16 || *p != '\0' || value <= 0 || value > 0x7fffffff) return false;
  pid = pid_t(value);
  return true;
}

}  // namespace

std::string folder_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? std::string("/") : path.substr(0, slash);
}

std::string resolve_output_target(const std::string& path) {
  std::string p = path;
  for (int hop = 0; hop < 40; ++hop) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    char buf[kMaxPath];
    const ssize_t n = ::readlink(p.c_str(), buf, sizeof buf);
    if (n <= 0 || std::size_t(n) >= sizeof buf) return p;  // unreadable: the checks report it
    const std::string to(buf, std::size_t(n));
    p = to.front() == '/' || p.find('/') == std::string::npos ? to : folder_of(p) + "/" + to;
  }
  refuse(path, "too many levels of symbolic links");
}

void check_output_target(const std::string& path, const std::string& target) {
  if (path.empty()) throw Error("output path is empty");
  const std::string via = target == path ? std::string() : " (the target of the link, '" + target + "')";
  const std::string folder = folder_of(target);
  struct stat st {};
  if (::stat(folder.c_str(), &st) != 0)
    refuse(path, "folder '" + folder + "' " +
                     (errno == ENOENT ? std::string("does not exist") : std::strerror(errno)) + via);
  if (!S_ISDIR(st.st_mode)) refuse(path, "'" + folder + "' is not a folder" + via);
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    refuse(path, "folder '" + folder + "' is not writable: " + std::strerror(errno) + via);
  if (::stat(target.c_str(), &st) != 0) return;  // a new file
  if (!S_ISREG(st.st_mode))
    refuse(path, (via.empty() ? std::string("it is ") : "'" + target + "' is ") + file_type_name(st.st_mode) +
                     ", not a regular file (refusing to replace it)");
  const std::lock_guard<std::mutex> lock(inputs_mutex());
  for (const Input& in : inputs()) {
    struct stat input {};
    if (::stat(in.absolute.c_str(), &input) == 0 && input.st_dev == st.st_dev && input.st_ino == st.st_ino)
      refuse(path, "it is the input file '" + in.path + "' (refusing to overwrite an input)");
  }
}

int existing_mode(const std::string& target) noexcept {
  struct stat st {};
  return ::stat(target.c_str(), &st) == 0 ? int(st.st_mode & 07777) : -1;
}

int register_temporary(const std::string& temp_path) noexcept {
  if (temp_path.size() >= kMaxPath) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int free = kFree;
    if (!g_state[std::size_t(i)].compare_exchange_strong(free, kFilling)) continue;
    std::memcpy(g_paths[i], temp_path.c_str(), temp_path.size() + 1);
    g_state[std::size_t(i)].store(kLive);
    return i;
  }
  return -1;
}

void unregister_temporary(int slot) noexcept {
  if (slot < 0 || slot >= kSlots) return;
  int live = kLive;
  g_state[std::size_t(slot)].compare_exchange_strong(live, kFree);  // kRemoving: the process is ending
}

void sweep_stale_temporaries(const std::string& target) noexcept {
  const std::size_t slash = target.find_last_of('/');
  const std::string prefix = (slash == std::string::npos ? target : target.substr(slash + 1)) + ".tmp-";
  const std::string folder = folder_of(target);
  DIR* dir = ::opendir(folder.c_str());
  if (!dir) return;
  try {
    while (const dirent* e = ::readdir(dir)) {
      pid_t pid = 0;
      if (!is_stale_name(e->d_name, prefix, pid) || pid == ::getpid()) continue;
      if (::kill(pid, 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to judge)
      const std::string file = folder + "/" + e->d_name;
      struct stat st {};
      if (::lstat(file.c_str(), &st) == 0 && S_ISREG(st.st_mode) && st.st_uid == ::geteuid())
        ::unlink(file.c_str());
    }
  } catch (...) {  // std::bad_alloc: the sweep is best effort
  }
  ::closedir(dir);
}

}  // namespace io

void check_output_path(const std::string& path) {
  io::check_output_target(path, io::resolve_output_target(path));
}

void protect_input(const std::string& path) {
  std::error_code ec;
  if (path.empty() || !std::filesystem::exists(path, ec)) return;
  std::string absolute = std::filesystem::absolute(path, ec).string();
  if (ec) absolute = path;
  const std::lock_guard<std::mutex> lock(io::inputs_mutex());
  io::inputs().push_back({path, std::move(absolute)});
}

void install_temporary_file_cleanup() {
  struct sigaction action {};
  action.sa_handler = io::on_terminating_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;  // e.g. nohup
    ::sigaction(sig, &action, nullptr);
  }
}

}  // namespace graspmap
