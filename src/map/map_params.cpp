// The field tables of the map's parameters (include/graspmap/parameters.hpp): MapParams's own
// numeric fields, SimulationParams, MeasureParams, SurfaceScanParams and AcceptanceParams. The
// checks, the parameters a map stores and the CLI's defaults, ranges and help all come from here.
#include <cmath>
#include <numbers>

#include "common/parameter_check.hpp"
#include "graspmap/error.hpp"
#include "graspmap/map_builder.hpp"

namespace graspmap {
namespace {}  // namespace

const std::vector<ParamField<MapParams>>& map_param_fields() {
  using P = MapParams;
  using R = ParamRange;
  static const std::vector<ParamField<P>> fields = {
      {"resolution", &P::resolution, R::Positive, "m", "Voxel size", 1.0},
      {"orientations", &P::orientations, R::Positive, "",
       "Orientations per voxel: Hopf grid 72, 576, 4608, ...; with the axis-aligned ones 88, 600, 4632, ..."},
      {"threads", &P::threads, R::NonNegative, "", "Worker threads (0 = all cores)", 4096},
  };
  return fields;
}

const std::vector<ParamField<SimulationParams>>& simulation_param_fields() {
  using P = SimulationParams;
  using R = ParamRange;
  static const std::vector<ParamField<P>> fields = {
      {"collision_margin", &P::collision_margin, R::Symmetric, "m",
       "Gap the open gripper must keep from every point; negative: tolerated depth", 0.05},
      {"compliance", &P::compliance, R::NonNegative, "m", "Pad compliance depth", 0.05},
      {"noise_band", &P::noise_band, R::NonNegative, "",
       "Contact band = compliance + this x the surface noise", 100},
      {"approach_clearance", &P::approach_clearance, R::NonNegative, "m",
       "Length of the approach corridor behind the gripper that must be free (0 = none)", 1.0},
  };
  return fields;
}

const std::vector<ParamField<MeasureParams>>& measure_param_fields() {
  using P = MeasureParams;
  using R = ParamRange;
  static const std::vector<ParamField<P>> fields = {
      {"friction", &P::friction, R::NonNegative, "", "Friction coefficient mu", 100},
      {"cone_edges", &P::cone_edges, R::Positive, "", "Edges of the linearised friction cone", 64},
      {"max_contacts_per_patch", &P::max_contacts_per_patch, R::Positive, "",
       "Contacts kept per finger patch for the wrench measures", 64},
      {"grip_force", &P::grip_force, R::NonNegative, "N",
       "Normal force of each pad (0 = the gripper file's force, else 20)", 1e4},
      {"object_mass", &P::object_mass, R::NonNegative, "kg",
       "Object mass for the weight the pads must hold (0 = density x the points' hull volume)", 1e4},
      {"density", &P::density, R::Positive, "kg/m^3", "Density for the mass estimate", 1e5},
      {"torsional_friction", &P::torsional_friction, R::NonNegative, "m",
       "Largest torsional friction coefficient of a pad: spin torque <= this x normal force", 1.0},
      {"acceleration", &P::acceleration, R::NonNegative, "m/s^2",
       "The pads hold the weight also while the object is accelerated by this along any axis", 1e3},
      {"angular_acceleration", &P::angular_acceleration, R::NonNegative, "rad/s^2",
       "... and while it is turned with this angular acceleration about any axis", 1e4},
  };
  return fields;
}

const std::vector<ParamField<SurfaceScanParams>>& surface_scan_param_fields() {
  using P = SurfaceScanParams;
  using R = ParamRange;
  static const std::vector<ParamField<P>> fields = {
      {"normal_cone", &P::normal_cone, R::NonNegative, "rad", "Surface scan: finger/normal cone half-angle",
       std::numbers::pi / 2},
      {"sample_spacing", &P::sample_spacing, R::NonNegative, "m",
       "Surface scan: sample spacing (0 = 1.5 x resolution, at most half the smallest pad side)", 1.0},
      {"margin_factor", &P::margin_factor, R::NonNegative, "",
       "Surface scan: sweeps grown by this many sample spacings", 100},
  };
  return fields;
}

const std::vector<ParamField<AcceptanceParams>>& acceptance_param_fields() {
  using P = AcceptanceParams;
  using R = ParamRange;
  static const std::vector<ParamField<P>> fields = {
      {"min_support", &P::min_support, R::NonNegative, "",
       "Keep grasps whose worst finger rests on at least this share of a full pad", 1.0},
      {"max_centroid_distance", &P::max_centroid_distance, R::NonNegative, "",
       "Keep grasps whose contacts' centroid is within this many object radii of its centroid (>= 1: all)",
       std::numeric_limits<double>::max(), true},
      {"max_push", &P::max_push, R::NonNegative, "m",
       "Keep grasps whose coupled jaws push the object at most this far before both touch (>= 1: all)",
       std::numeric_limits<double>::max(), true},
      {"max_friction_load", &P::max_friction_load, R::Positive, "",
       "Keep grasps whose pads need at most this share of their friction to hold the weight (inf: all)",
       std::numeric_limits<double>::max(), true},
  };
  return fields;
}

void check(const MapParams& p) {
  require_fields(p, map_param_fields(), "MapParams");
  require_fields(p.simulation, simulation_param_fields(), "SimulationParams");
  require_fields(p.measures, measure_param_fields(), "MeasureParams");
  require_fields(p.surface, surface_scan_param_fields(), "SurfaceScanParams");
  require_fields(p.acceptance, acceptance_param_fields(), "AcceptanceParams");
  require_parameter(p.measures.cone_edges >= 3, "MeasureParams", "cone_edges", ">= 3", p.measures.cone_edges);
  if (const std::string problem = p.weights.problem(); !problem.empty())
    throw Error("MapParams::weights: " + problem);
}

namespace {
template <class Params>
void store(std::map<std::string, double>& out, const Params& p,
           const std::vector<ParamField<Params>>& fields) {
  for (const ParamField<Params>& f : fields) out[f.name] = f.get(p);
}
}  // namespace

std::map<std::string, double> stored_parameters(const MapParams& resolved) {
  std::map<std::string, double> out;
  store(out, resolved, map_param_fields());
  store(out, resolved.simulation, simulation_param_fields());
  store(out, resolved.measures, measure_param_fields());
  store(out, resolved.surface, surface_scan_param_fields());
  store(out, resolved.acceptance, acceptance_param_fields());
  out["require_friction_cone"] = resolved.acceptance.friction_cone ? 1.0 : 0.0;
  return out;
}

}  // namespace graspmap
