#pragma once
// Command-line options made from a parameter struct's field table (graspmap/parameters.hpp):
// the option's default is the struct's current value, its range check the table's (NaN and,
// unless the field allows it, inf are refused) and its help the table's line with the unit.
// Included only by the files that build the CLI11 parser.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "graspmap/parameters.hpp"
#include "number_checks.hpp"
#include "parameter_flags.hpp"

namespace graspmap::cli {

template <class Params>
const ParamField<Params>& find_field(const std::vector<ParamField<Params>>& table, std::string_view name) {
  for (const ParamField<Params>& f : table)
    if (name == f.name) return f;
  throw std::logic_error(fmt::format("no parameter field '{}'", name));
}

/// "Pad depth (m)"; a help line that ends in a parenthesis gets the unit inside it:
/// "Corridor length (m; 0 = none)".
inline std::string help_with_unit(std::string_view help, std::string_view unit) {
  if (unit.empty()) return std::string(help);
  const std::size_t open = help.rfind(" (");
  if (!help.empty() && help.back() == ')' && open != std::string_view::npos)
    return fmt::format("{} ({}; {}", help.substr(0, open), unit, help.substr(open + 2));
  return fmt::format("{} ({})", help, unit);
}

/// A CLI11 check that accepts what `field` accepts.
template <class Params>
CLI::Validator field_validator(const ParamField<Params>& field) {
  return number_check(field.range_text(), [field](double v) { return field.accepts(v); });
}

/// One option per (field, flag) of `flags`, bound to `params`.
template <class Params>
void add_field_options(CLI::App* app, Params& params, const std::vector<ParamField<Params>>& table,
                       std::span<const ParamFlag> flags) {
  for (const ParamFlag& flag : flags) {
    const ParamField<Params>& f = find_field(table, flag.field);
    const std::string help = help_with_unit(f.help, f.unit);
    std::visit(
        [&](auto member) {
          app->add_option(flag.flag, params.*member, help)
              ->default_val(params.*member)
              ->check(field_validator(f));
        },
        f.member);
  }
}

}  // namespace graspmap::cli
