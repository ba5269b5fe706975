#pragma once
// Field tables of the parameter structs: one place that names each numeric field, its unit, the
// values it accepts and what it means. The library checks the struct against its table (errors
// name "Struct::field"), stores and prints the parameters from it, and the CLI takes each
// option's default and help from it, so a field is described once.
#include <string>
#include <variant>
#include <vector>

namespace graspmap {

/// Which values a numeric parameter accepts (non-finite values never pass).
enum class ParamRange {
  Positive,     ///< > 0
  NonNegative,  ///< >= 0
};

template <class Params>
struct ParamField {
  const char* name;  ///< the member's name, "object_mass"
  std::variant<double Params::*, int Params::*> member;
  ParamRange range;
  const char* unit;  ///< SI unit, "" for pure numbers
  const char* help;  ///< one line

  double get(const Params& p) const {
    return std::visit([&](auto m) { return double(p.*m); }, member);
  }
  bool accepts(double v) const {
    return v == v && v - v == 0 && (range == ParamRange::Positive ? v > 0 : v >= 0);
  }
  /// "> 0" or ">= 0".
  const char* range_text() const { return range == ParamRange::Positive ? "> 0" : ">= 0"; }
};

}  // namespace graspmap
