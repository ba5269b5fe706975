#pragma once
// One-line errors for invalid numeric parameters: "<Struct>::<field>: must be <what>, got <v>".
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

inline void require_parameter(bool ok, const char* group, const char* field, const char* what, double got) {
  if (!ok)
    throw Error(std::string(group) + "::" + field + ": must be " + what + ", got " + format_parameter(got));
}

/// Checks every field of `params` against its table (parameters.hpp).
template <class Params, class Table>
void require_fields(const Params& params, const Table& table, const char* group) {
  for (const auto& f : table)
    require_parameter(f.accepts(f.get(params)), group, f.name, f.range_text().c_str(), f.get(params));
}

}  // namespace graspmap
