#pragma once
// The CLI's names for library parameters. Each option that sets a field of a parameter struct is
// listed here once, as (field, flag); the option's default, range and help come from the
// struct's field table (graspmap/parameters.hpp), and library errors that name the parameter
// ("MapParams::resolution: must be > 0") are reported with the option a user typed
// ("--resolution: must be > 0").
#include <span>
#include <string>

namespace graspmap::cli {

struct ParamFlag {
  const char* field;  ///< the member's name in its struct's field table
  const char* flag;   ///< the command-line option
};

// compute's options, by struct (normal_cone is set in degrees by --normal-cone, apps/main.cpp).
std::span<const ParamFlag> map_flags();         // MapParams
std::span<const ParamFlag> simulation_flags();  // SimulationParams
std::span<const ParamFlag> measure_flags();     // MeasureParams
std::span<const ParamFlag> surface_flags();     // SurfaceScanParams
std::span<const ParamFlag> acceptance_flags();  // AcceptanceParams
// validate's options that set PhysicsParams fields directly.
std::span<const ParamFlag> physics_flags();
// plan's options that set PlanParams fields directly (the angles are set in degrees, apps/plan_command.cpp).
std::span<const ParamFlag> plan_flags();

/// `message` with every parameter name that has a command-line option replaced by the option.
std::string with_option_names(std::string message);

}  // namespace graspmap::cli
