#pragma once
// LZF decompression (the codec of PCD "binary_compressed" data). Private to the library.
#include <cstddef>
#include <string>

namespace graspmap::io {

/// Decompresses `size` bytes of LZF data into exactly `expected_size` bytes.
/// Returns false when the data is corrupt or does not decompress to that size.
bool lzf_decompress(const char* data, std::size_t size, std::string& out, std::size_t expected_size);

}  // namespace graspmap::io
