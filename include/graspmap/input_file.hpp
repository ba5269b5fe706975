#pragma once
// Input files (graspmap::io): every reader of the library takes its input through these, so that
// a path naming a folder, a device (/dev/zero, /dev/urandom), a FIFO or a socket is refused at
// once, before anything is read: no hang on a pipe, no unbounded read of a device.
#include <cstddef>
#include <string>

namespace graspmap {

/// Throws graspmap::Error "cannot open '<path>': <reason>" unless `path` names (through symbolic
/// links) an existing regular file, e.g. "cannot open 'x': it is a FIFO (named pipe), not a
/// regular file". Never blocks.
void check_input_file(const std::string& path);

/// The content of the regular file `path` (checked as check_input_file does, on the opened file),
/// at most `max_bytes` of it from the start. Throws graspmap::Error "cannot open '<path>': <reason>"
/// or "cannot read '<path>': <reason>".
std::string read_input_file(const std::string& path, std::size_t max_bytes = std::size_t(-1));

}  // namespace graspmap
