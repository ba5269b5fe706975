#include "io/lzf.hpp"

namespace graspmap::io {

// LZF stream: a control byte c; c < 32: c+1 literal bytes follow; else a back reference of
// length (c >> 5) + 2 (a length of 7 is extended by the next byte) to offset
// ((c & 31) << 8 | next byte) + 1 bytes back in the output. References may overlap.
bool lzf_decompress(const char* data, std::size_t size, std::string& out, std::size_t expected_size) {
  out.assign(expected_size, '\0');
  const auto* in = reinterpret_cast<const unsigned char*>(data);
  std::size_t ip = 0, op = 0;
  while (ip < size) {
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {
      const std::size_t len = ctrl + 1;
      if (ip + len > size || op + len > expected_size) return false;
      for (std::size_t i = 0; i < len; ++i) out[op++] = char(in[ip++]);
      continue;
    }
    std::size_t len = ctrl >> 5;
    if (len == 7) {
      if (ip >= size) return false;
      len += in[ip++];
    }
    if (ip >= size) return false;
    const std::size_t back = ((std::size_t(ctrl & 31) << 8) | in[ip++]) + 1;
    len += 2;
    if (back > op || op + len > expected_size) return false;
    for (std::size_t i = 0; i < len; ++i, ++op) out[op] = out[op - back];
  }
  return op == expected_size;
}

}  // namespace graspmap::io
