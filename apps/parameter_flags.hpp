#pragma once
// The CLI's names for library parameters. Library errors name the parameter
// ("MapParams::resolution: must be > 0"); the CLI reports them with the option a user typed
// ("--resolution: must be > 0").
#include <string>

namespace graspmap::cli {

/// `message` with every parameter name that has a command-line option replaced by the option.
std::string with_option_names(std::string message);

}  // namespace graspmap::cli
