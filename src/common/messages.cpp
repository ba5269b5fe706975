#include "common/messages.hpp"

#include <cstdio>

#include "graspmap/error.hpp"

namespace graspmap::detail {

void fail(const std::string& file, const std::string& what) {
  throw Error(file.empty() ? what : file + ": " + what);  // a cloud made in memory has no source
}

std::string quote(std::string_view token) {
  constexpr std::size_t kMax = 40;
  std::string out = "'";
  for (std::size_t i = 0; i < token.size() && i < kMax; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    if (c >= 32 && c < 127) {
      out += char(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  if (token.size() > kMax) out += "...";
  return out + "'";
}

}  // namespace graspmap::detail
