#pragma once
// --json and -q, which every subcommand takes (docs/cli.md, "Output").
#include <CLI/CLI.hpp>
#include <string>

namespace graspmap::cli {

inline void add_output_flags(CLI::App* command, bool& json, bool& quiet, const std::string& json_help) {
  command->add_flag("--json", json, json_help + "; errors as a JSON object on stderr");
  command->add_flag("--quiet,-q", quiet, "No progress output (warnings and errors still go to stderr)");
}

}  // namespace graspmap::cli
