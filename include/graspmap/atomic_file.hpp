#pragma once
// Atomic file replacement and the output policy (graspmap::io; every writer of output files uses
// it: maps, PCD, JSON, HTML reports, validation outputs). docs/map-format.md, "Guarantees".
// The content is written to "<target>.tmp-<pid>-<random>" in the target's folder and renamed over
// the target on commit(), so readers see either the old file or the complete new one, never a
// partial file. Without commit() the temporary is removed, and an existing file is left intact.
//
//   AtomicFile out(path);                 // throws graspmap::Error when path may not be written
//   write_everything_to(out.temp_path()); // any writer that creates the file itself,
//                                         // or out.write(bytes) for contents in memory
//   out.commit();                         // fsync + rename; throws graspmap::Error on failure
//
// The policy (check_output_path): the folder must exist and be writable; an existing target must
// be a regular file (a folder, device node, FIFO or socket is refused, never replaced); a symbolic
// link is written through to the file it names (the link stays a link); the new file keeps an
// existing target's permission bits (a new file gets 0666 less the umask); a file registered with
// protect_input() is never replaced. Temporaries of dead processes next to the target are removed
// by the next AtomicFile for that target.
#include <string>
#include <string_view>

namespace graspmap {

class AtomicFile {
 public:
  /// Chooses the temporary name and sweeps stale temporaries; creates nothing. Throws
  /// graspmap::Error naming final_path when check_output_path refuses it.
  explicit AtomicFile(std::string final_path);
  ~AtomicFile();  ///< removes the temporary if commit() was not reached (never throws)
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::string& final_path() const { return final_path_; }
  /// The file that commit() replaces: final_path, or the file its symbolic links lead to.
  const std::string& target_path() const { return target_path_; }
  const std::string& temp_path() const { return temp_path_; }
  bool committed() const { return committed_; }

  /// Creates the temporary (exclusively) and writes `contents` to it, for writers that have the
  /// whole file in memory. Throws graspmap::Error "<final_path>: cannot write: <reason>".
  void write(std::string_view contents);

  /// Flushes the temporary to disk and renames it over the target (after checking the policy
  /// again, and giving the temporary the target's permission bits). On failure it removes the
  /// temporary and throws graspmap::Error ("<final_path>: cannot replace: <reason>", or the
  /// policy's "cannot write" message); the old file, if any, is untouched. Calling it twice is an
  /// error.
  void commit();

  /// Removes the temporary now (idempotent); commit() is then no longer possible.
  void discard() noexcept;

 private:
  std::string final_path_;
  std::string target_path_;
  std::string temp_path_;
  int slot_ = -1;  ///< in the registry of live temporaries the signal handlers remove
  bool committed_ = false;
  bool discarded_ = false;
};

/// Writes `contents` to `path` atomically (AtomicFile + O_EXCL temporary). Throws graspmap::Error
/// "<path>: cannot write: <reason>" on failure; an existing file is left intact.
void write_file_atomically(const std::string& path, std::string_view contents);

/// The checks AtomicFile makes, for callers that want them before long work (the CLI checks
/// every output before computing). Throws graspmap::Error "<path>: cannot write: <reason>" when
/// the folder is missing, not a folder or not writable, when the target (after symbolic links)
/// exists and is not a regular file, or when it is a protected input.
void check_output_path(const std::string& path);

/// Registers an input of this process: no AtomicFile may replace the file at `path`, whatever
/// path names it (compared by device and inode at each write, so through links and relative paths
/// too). A path that does not exist (now or at the write) protects nothing. Thread-safe; the
/// registration lasts until the process ends.
void protect_input(const std::string& path);

/// Installs handlers for SIGINT, SIGTERM and SIGHUP that remove the temporaries of the
/// AtomicFiles alive at that moment, then restore the default disposition and raise the signal
/// again, so that the process still ends by that signal (exit status 128 + signal in a shell).
/// For programs (the CLI calls it first thing); a library never installs handlers by itself.
void install_temporary_file_cleanup();

}  // namespace graspmap
