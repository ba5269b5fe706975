#pragma once
// CLI11 checks for numeric options with readable bounds: CLI::Range prints its bounds with
// std::to_string, so CLI::NonNegativeNumber (a range up to DBL_MAX) showed a 309-digit number.
// These say "--downsample: must be >= 0, got -1" and refuse NaN. The field tables' options
// (field_option.hpp) use number_check too.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace graspmap::cli {

/// Accepts the numbers for which `accepts` holds (NaN never); otherwise "must be <rule>, got X"
/// ("not a number: 'X'" for text). `rule` is also what --help shows.
CLI::Validator number_check(const std::string& rule, std::function<bool(double)> accepts);

CLI::Validator at_least(double lo);  ///< ">= lo" (no upper limit; inf allowed)
CLI::Validator positive();           ///< "> 0" (no upper limit; inf allowed)

}  // namespace graspmap::cli
