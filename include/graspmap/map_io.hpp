#pragma once
// Map files (graspmap::io): HDF5, readable with h5py alone (docs/map-format.md).
#include <optional>
#include <string>
#include <string_view>

#include "graspmap/map.hpp"
#include "graspmap/progress.hpp"

namespace graspmap {

/// The map file layout's version (the `format_version` attribute, docs/map-format.md).
inline constexpr int kMapFormatVersion = 1;

/// The names the map file and the CLI use: "surface", "volume".
const char* to_string(ScanMethod method);
/// "single_view", "complete", "not_computed", or "" for Observation::Unknown.
const char* to_string(Observation observation);
/// The inverse of to_string; nullopt for any other text.
std::optional<ScanMethod> parse_scan_method(std::string_view text);
std::optional<Observation> parse_observation(std::string_view text);

/// Writes the map atomically (temporary file in the same folder, then rename). Throws
/// graspmap::Error naming the file on failure; an existing file is left intact. Reports
/// ProgressStage::Writing (bytes of cell data written, in slabs of about 1 MiB) to `progress`;
/// graspmap::Cancelled when it returns false (nothing is written then). The file does not depend
/// on it.
void write_map(const GraspMap& map, const std::string& path, const ProgressFn& progress = {});

/// Reads a map written by write_map. Throws graspmap::Error naming the file and the missing or
/// malformed dataset/attribute.
GraspMap read_map(const std::string& path);

}  // namespace graspmap
