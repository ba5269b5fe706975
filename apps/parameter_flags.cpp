#include "parameter_flags.hpp"

#include <string_view>
#include <utility>

namespace graspmap::cli {

namespace {
// Longest names first where one is a prefix of another.
constexpr std::pair<std::string_view, std::string_view> kOptions[] = {
    {"MapParams::resolution", "--resolution"},
    {"MapParams::orientations", "--orientations"},
    {"MapParams::threads", "--threads"},
    {"MeasureParams::wrench is off", "--wrench is not given"},
    {"MeasureParams::friction", "--friction"},
    {"SimulationParams::collision_margin", "--collision-margin"},
    {"SimulationParams::compliance", "--compliance"},
    {"SimulationParams::approach_clearance", "--approach-clearance"},
    {"SupportParams::up", "--up"},
    {"SupportParams::height", "--support z=H"},
    {"SupportParams::plane", "--support plane=a,b,c,d"},
    {"AcceptanceParams::min_support", "--min-support"},
    {"AcceptanceParams::max_centroid_distance", "--max-centroid-distance"},
    {"AcceptanceParams::max_push", "--max-push"},
    {"AcceptanceParams::max_friction_load", "--max-friction-load"},
    {"MeasureParams::grip_force", "--grip-force"},
    {"MeasureParams::object_mass", "--mass"},
    {"MeasureParams::density", "--density"},
    {"MeasureParams::torsional_friction", "--torsional-friction"},
    {"MeasureParams::angular_acceleration", "--angular-acceleration"},
    {"MeasureParams::acceleration", "--acceleration"},
    {"SurfaceScanParams::sample_spacing", "--sample-spacing"},
    {"SurfaceScanParams::margin_factor", "--margin-factor"},
    {"SurfaceScanParams::normal_cone", "--normal-cone"},
    {"ValidationParams::record_trial", "--record-trial"},
    {"TrialSelectionParams: stratified, top_k and top10_sample are all 0",
     "--trials, --top-k and --top10-sample are all 0"},
    {"PhysicsParams::object_mass", "--mass"},
    {"PhysicsParams::finger_force", "--force"},
    {"PhysicsParams::friction", "--friction"},
    {"PhysicsParams::timestep", "--timestep"},
    {"PhysicsParams::lift_height", "--lift"},
    {"PhysicsParams::lift_time", "--lift-time"},
    {"PhysicsParams::hold_time", "--hold"},
    {"PhysicsParams::min_pads", "--min-pads"},
};
}  // namespace

std::string with_option_names(std::string message) {
  for (const auto& [name, option] : kOptions)
    for (std::size_t at = message.find(name); at != std::string::npos;
         at = message.find(name, at + option.size()))
      message.replace(at, name.size(), option);
  return message;
}

}  // namespace graspmap::cli
