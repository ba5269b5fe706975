#pragma once
// One-line errors for invalid numeric parameters: "<group>: '<field>' must be <what>, got <v>".
#include <sstream>
#include <string>

#include "graspmap/error.hpp"

namespace graspmap {

inline std::string format_parameter(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

inline void require_parameter(bool ok, const char* group, const char* field, const char* what,
                              double got) {
  if (!ok)
    throw Error(std::string(group) + ": '" + field + "' must be " + what + ", got " +
                format_parameter(got));
}

}  // namespace graspmap
