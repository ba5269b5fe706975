#pragma once
// FNV-1a 64-bit hashes (graspmap::io): the input file's fingerprint stored in maps.
#include <cstdint>
#include <string>
#include <string_view>

namespace graspmap {

inline constexpr std::uint64_t kFnv1a64Offset = 0xcbf29ce484222325ull;
inline constexpr std::uint64_t kFnv1a64Prime = 0x100000001b3ull;

/// FNV-1a 64-bit of `bytes`, continuing from `state` (pass the previous result to hash in parts).
std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t state = kFnv1a64Offset);

/// 16 lower-case hex digits, most significant first (e.g. "cbf29ce484222325" for no bytes).
std::string hex16(std::uint64_t value);

/// hex16(fnv1a64(every byte of the file)). Throws graspmap::Error "<path>: cannot read: <reason>".
std::string file_fnv1a64(const std::string& path);

}  // namespace graspmap
