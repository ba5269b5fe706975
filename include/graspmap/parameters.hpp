#pragma once
// Field tables of the parameter structs: one place that names each numeric field, its unit, the
// values it accepts and what it means. The library checks the struct against its table (errors
// name "Struct::field"), stores and prints the parameters from it, and the CLI takes each
// option's default, range and help from it, so a field is described once.
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

namespace graspmap {

/// The lower end of the values a numeric parameter accepts.
enum class ParamRange {
  Positive,     ///< > 0
  NonNegative,  ///< >= 0
  Symmetric,    ///< >= -max (and <= max)
};

template <class Params>
struct ParamField {
  const char* name;  ///< the member's name, "object_mass"
  std::variant<double Params::*, int Params::*> member;
  ParamRange range;
  const char* unit;                                 ///< SI unit, "" for pure numbers
  const char* help;                                 ///< one line
  double max = std::numeric_limits<double>::max();  ///< largest finite value accepted
  bool infinite = false;                            ///< +inf is accepted too (it means "off"); NaN never is

  double get(const Params& p) const {
    return std::visit([&](auto m) { return double(p.*m); }, member);
  }
  bool accepts(double v) const {
    if (v != v) return false;
    if (v == std::numeric_limits<double>::infinity()) return infinite;
    const bool low = range == ParamRange::Positive      ? v > 0
                     : range == ParamRange::NonNegative ? v >= 0
                                                        : v >= -max;
    return low && v <= max;
  }
  /// "> 0", "within [0, 1]", ">= 0, or inf", "within [-0.05, 0.05]".
  std::string range_text() const {
    std::ostringstream s;
    s.precision(9);
    const bool bounded = max < std::numeric_limits<double>::max();
    if (range == ParamRange::Symmetric)
      s << "within [" << -max << ", " << max << "]";
    else if (!bounded)
      s << (range == ParamRange::Positive ? "> 0" : ">= 0");
    else
      s << "within " << (range == ParamRange::Positive ? "(0, " : "[0, ") << max << "]";
    if (infinite) s << ", or inf";
    return s.str();
  }
};

}  // namespace graspmap
