#include "number_checks.hpp"

#include <fmt/core.h>

#include <cmath>
#include <stdexcept>
#include <utility>

namespace graspmap::cli {

CLI::Validator number_check(const std::string& rule, std::function<bool(double)> accepts) {
  return CLI::Validator(
      [rule, accepts = std::move(accepts)](std::string& input) -> std::string {
        double v = 0;
        try {
          std::size_t used = 0;
          v = std::stod(input, &used);
          if (used != input.size()) return "not a number: '" + input + "'";
        } catch (const std::out_of_range&) {
          v = std::strtod(input.c_str(), nullptr);  // beyond double: +-inf or 0, judged below
        } catch (const std::exception&) {
          return "not a number: '" + input + "'";
        }
        return !std::isnan(v) && accepts(v) ? std::string() : "must be " + rule + ", got " + input;
      },
      rule);
}

CLI::Validator at_least(double lo) {
  return number_check(fmt::format(">= {:g}", lo), [lo](double v) { return v >= lo; });
}

CLI::Validator positive() {
  return number_check("> 0", [](double v) { return v > 0; });
}

}  // namespace graspmap::cli
