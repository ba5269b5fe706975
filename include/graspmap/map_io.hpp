#pragma once
// Map files (graspmap::io): HDF5, readable with h5py alone (docs/map-format.md).
#include <string>

#include "graspmap/map.hpp"

namespace graspmap {

/// Writes the map atomically (temporary file in the same folder, then rename). Throws
/// graspmap::Error naming the file on failure; an existing file is left intact.
void write_map(const GraspMap& map, const std::string& path);

/// Reads a map written by write_map. Throws graspmap::Error naming the file and the missing or
/// malformed dataset/attribute.
GraspMap read_map(const std::string& path);

}  // namespace graspmap
