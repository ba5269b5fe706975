#include "parameter_flags.hpp"

#include <algorithm>
#include <string_view>
#include <utility>
#include <vector>

namespace graspmap::cli {

namespace {
constexpr ParamFlag kMap[] = {
    {"resolution", "--resolution"}, {"orientations", "--orientations"}, {"threads", "--threads"}};
constexpr ParamFlag kSimulation[] = {{"approach_clearance", "--approach-clearance"},
                                     {"compliance", "--compliance"},
                                     {"collision_margin", "--collision-margin"}};
constexpr ParamFlag kMeasure[] = {{"friction", "--friction"},
                                  {"object_mass", "--mass"},
                                  {"density", "--density"},
                                  {"grip_force", "--grip-force"},
                                  {"torsional_friction", "--torsional-friction"},
                                  {"acceleration", "--acceleration"},
                                  {"angular_acceleration", "--angular-acceleration"}};
constexpr ParamFlag kSurface[] = {{"sample_spacing", "--sample-spacing"},
                                  {"margin_factor", "--margin-factor"}};
constexpr ParamFlag kAcceptance[] = {{"min_support", "--min-support"},
                                     {"max_centroid_distance", "--max-centroid-distance"},
                                     {"max_push", "--max-push"},
                                     {"max_friction_load", "--max-friction-load"}};
constexpr ParamFlag kPlan[] = {{"downsample", "--downsample"},
                               {"min_table_points", "--min-table-points"},
                               {"table_gap", "--table-gap"},
                               {"max_width", "--max-width"},
                               {"k", "-k"},
                               {"min_distance", "--min-distance"},
                               {"retreat_distance", "--retreat-distance"},
                               {"unobserved_tolerance", "--unobserved-tolerance"},
                               {"unobserved_margin", "--unobserved-margin"}};
constexpr ParamFlag kPhysics[] = {{"finger_force", "--force"},
                                  {"close_speed", "--close-speed"},
                                  {"table_friction", "--table-friction"},
                                  {"settle_time", "--settle-time"},
                                  {"timestep", "--timestep"},
                                  {"lift_height", "--lift"},
                                  {"lift_time", "--lift-time"},
                                  {"hold_time", "--hold"},
                                  {"shake_translation", "--shake-translation"},
                                  {"shake_rotation", "--shake-rotation"},
                                  {"shake_frequency", "--shake-frequency"},
                                  {"shake_cycles", "--shake-cycles"},
                                  {"max_slip", "--max-slip"},
                                  {"min_pads", "--min-pads"}};

// Names with an option that no table lists: validate's map-derived defaults, the option a
// rule's message means, the support's spellings.
constexpr std::pair<std::string_view, std::string_view> kOther[] = {
    {"MeasureParams::wrench is off", "--no-wrench is given"},
    {"MeasureParams::volume is off", "--volume is not given"},
    {"SurfaceScanParams::normal_cone", "--normal-cone (radians)"},
    {"SupportParams::up", "--up"},
    {"ObjectInputParams::downsample", "--downsample"},
    {"SamplingParams::spacing", "--mesh-spacing"},
    {"SamplingParams::point_count", "--points"},
    {"PhysicsParams::sphere_radius", "--sphere-radius"},
    {"SupportParams::height", "--support z=H"},
    {"SupportParams::plane", "--support plane=a,b,c,d"},
    {"ValidationParams::record_trial", "--record-trial"},
    {"TrialSelectionParams: stratified, top_k and top10_sample are all 0",
     "--trials, --top-k and --top10-sample are all 0"},
    {"CameraIntrinsics::width", "--width"},
    {"CameraIntrinsics::height", "--height"},
    {"CameraIntrinsics::fx", "--fx"},
    {"CameraIntrinsics::fy", "--fy"},
    {"CameraIntrinsics::cx", "--cx"},
    {"CameraIntrinsics::cy", "--cy"},
    {"view_from_direction::distance", "--distance"},
    {"view_from_direction::direction", "--direction"},
    {"views_on_sphere::count", "--views"},
    {"convex_pieces_from_points::concavity", "--concavity"},
    {"convex_pieces_from_points::depth", "--piece-depth"},
    {"PhysicsParams::object_mass", "--mass"},
    {"PhysicsParams::friction", "--friction"},
    {"PlanParams::approach_cone", "--approach-cone (radians; the option takes degrees)"},
    {"PlanParams::min_angle", "--min-angle (radians; the option takes degrees)"},
    {"PlanParams::approach_direction", "--approach-dir"},
    {"PlanParams::cluster", "--cluster"},
    {"PlanParams::pick", "--pick"},
    {"PlanParams::viewpoint", "--viewpoint"},
    {"SegmentParams::min_cluster_points", "--min-cluster-points"},
};

// (Struct::field, flag), longest names first so that none is replaced inside a longer one
// ("MeasureParams::acceleration" inside "MeasureParams::angular_acceleration" cannot happen with
// the struct prefix, but "X::a" inside "X::ab" could).
std::vector<std::pair<std::string, std::string>> all_names() {
  std::vector<std::pair<std::string, std::string>> names;
  const std::pair<const char*, std::span<const ParamFlag>> groups[] = {{"MapParams", kMap},
                                                                       {"SimulationParams", kSimulation},
                                                                       {"MeasureParams", kMeasure},
                                                                       {"SurfaceScanParams", kSurface},
                                                                       {"AcceptanceParams", kAcceptance},
                                                                       {"PhysicsParams", kPhysics},
                                                                       {"PlanParams", kPlan}};
  for (const auto& [group, flags] : groups)
    for (const ParamFlag& f : flags) names.emplace_back(std::string(group) + "::" + f.field, f.flag);
  for (const auto& [name, option] : kOther) names.emplace_back(name, option);
  std::stable_sort(names.begin(), names.end(),
                   [](const auto& a, const auto& b) { return a.first.size() > b.first.size(); });
  return names;
}
}  // namespace

std::span<const ParamFlag> map_flags() { return kMap; }
std::span<const ParamFlag> simulation_flags() { return kSimulation; }
std::span<const ParamFlag> measure_flags() { return kMeasure; }
std::span<const ParamFlag> surface_flags() { return kSurface; }
std::span<const ParamFlag> acceptance_flags() { return kAcceptance; }
std::span<const ParamFlag> physics_flags() { return kPhysics; }
std::span<const ParamFlag> plan_flags() { return kPlan; }

std::string with_option_names(std::string message) {
  static const std::vector<std::pair<std::string, std::string>> names = all_names();
  for (const auto& [name, option] : names)
    for (std::size_t at = message.find(name); at != std::string::npos;
         at = message.find(name, at + option.size()))
      message.replace(at, name.size(), option);
  return message;
}

}  // namespace graspmap::cli
