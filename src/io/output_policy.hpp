#pragma once
// The output policy behind AtomicFile (include/graspmap/atomic_file.hpp): where a write lands,
// what it may replace, the registry of live temporaries that the signal handlers remove, and the
// sweep of stale ones. Private to the library.
#include <string>

namespace graspmap::io {

/// The folder part of a path ("." for a bare name).
std::string folder_of(const std::string& path);

/// The file a write to `path` replaces: `path` with its symbolic links followed (a relative link
/// target counts from the link's folder); the last name may not exist yet. Throws
/// graspmap::Error "<path>: cannot write: ..." on a loop of links.
std::string resolve_output_target(const std::string& path);

/// check_output_path for `target` = resolve_output_target(path); messages name `path`.
void check_output_target(const std::string& path, const std::string& target);

/// Permission bits of an existing target, or -1 when it does not exist.
int existing_mode(const std::string& target) noexcept;

/// Adds a live temporary to the registry the signal handlers empty; returns its slot, or -1 when
/// the registry is full (then a signal leaves that temporary for the next sweep).
int register_temporary(const std::string& temp_path) noexcept;
void unregister_temporary(int slot) noexcept;

/// Removes the regular files "<name>.tmp-<pid>-<16 hex digits>" next to `target` (owned by this
/// user) whose process no longer exists on this host. Never throws.
void sweep_stale_temporaries(const std::string& target) noexcept;

}  // namespace graspmap::io
