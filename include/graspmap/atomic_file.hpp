#pragma once
// Atomic file replacement (graspmap::io; every writer of output files uses it).
// The content is written to "<final>.tmp-<pid>-<random>" in the same folder and renamed over the
// final path on commit(), so readers see either the old file or the complete new one, never a
// partial file. Without commit() the temporary is removed, and an existing file is left intact.
//
//   AtomicFile out(path);                 // throws graspmap::Error if the folder is missing
//   write_everything_to(out.temp_path()); // any writer that creates the file itself,
//                                         // or out.write(bytes) for contents in memory
//   out.commit();                         // fsync + rename; throws graspmap::Error on failure
#include <string>
#include <string_view>

namespace graspmap {

class AtomicFile {
 public:
  /// Chooses the temporary name; creates nothing. Throws graspmap::Error naming final_path when
  /// its folder does not exist (or is not a folder) or final_path is an existing folder.
  explicit AtomicFile(std::string final_path);
  ~AtomicFile();  ///< removes the temporary if commit() was not reached (never throws)
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::string& final_path() const { return final_path_; }
  const std::string& temp_path() const { return temp_path_; }
  bool committed() const { return committed_; }

  /// Creates the temporary (exclusively) and writes `contents` to it, for writers that have the
  /// whole file in memory. Throws graspmap::Error "<final_path>: cannot write: <reason>".
  void write(std::string_view contents);

  /// Flushes the temporary to disk and renames it over final_path. On failure it removes the
  /// temporary and throws graspmap::Error ("<final_path>: cannot replace: <reason>"); the old
  /// file, if any, is untouched. Calling it twice is an error.
  void commit();

  /// Removes the temporary now (idempotent); commit() is then no longer possible.
  void discard() noexcept;

 private:
  std::string final_path_;
  std::string temp_path_;
  bool committed_ = false;
  bool discarded_ = false;
};

/// Writes `contents` to `path` atomically (AtomicFile + O_EXCL temporary). Throws graspmap::Error
/// "<path>: cannot write: <reason>" on failure; an existing file is left intact.
void write_file_atomically(const std::string& path, std::string_view contents);

}  // namespace graspmap
