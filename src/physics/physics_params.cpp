// The field table of PhysicsParams: checks, the stored/printed parameters and the CLI's defaults
// and help all come from here (include/graspmap/parameters.hpp).
#include <string>

#include "common/parameter_check.hpp"
#include "graspmap/physics.hpp"

namespace graspmap {

const std::vector<ParamField<PhysicsParams>>& physics_param_fields() {
  using P = PhysicsParams;
  using R = ParamRange;
  static const std::vector<ParamField<P>> fields = {
      {"friction", &P::friction, R::Positive, "", "Coulomb friction mu (tangential)"},
      {"torsional_friction", &P::torsional_friction, R::NonNegative, "m",
       "Torsional friction: spin torque <= this x normal force"},
      {"finger_force", &P::finger_force, R::NonNegative, "N",
       "Squeeze force per finger (0 = the gripper's force, else 20 N)"},
      {"close_speed", &P::close_speed, R::NonNegative, "m/s",
       "Free closing speed of each pad (0 = the gripper's close_speed, else 0.1 m/s)"},
      {"finger_mass", &P::finger_mass, R::Positive, "kg", "Mass of each finger (pad + link)"},
      {"finger_inertia", &P::finger_inertia, R::NonNegative, "kg",
       "Reflected drive inertia along the closing direction"},
      {"object_mass", &P::object_mass, R::Positive, "kg", "Object mass"},
      {"hull_tolerance", &P::hull_tolerance, R::NonNegative, "m",
       "Collision hulls simplified to within this (0: exact)"},
      {"timestep", &P::timestep, R::Positive, "s", "Simulation time step"},
      {"gravity", &P::gravity, R::NonNegative, "m/s^2",
       "Gravity along -z of the object frame (-normal of a table)"},
      {"table_friction", &P::table_friction, R::NonNegative, "", "Coulomb friction mu of the table"},
      {"settle_time", &P::settle_time, R::NonNegative, "s",
       "With a table: the object settles on it this long first"},
      {"close_time_max", &P::close_time_max, R::Positive, "s", "The fingers must stall before this"},
      {"stall_speed", &P::stall_speed, R::Positive, "m/s", "Fingers stalled when all are slower than this"},
      {"stall_time", &P::stall_time, R::NonNegative, "s", "... for this long"},
      {"lift_height", &P::lift_height, R::NonNegative, "m", "Lift height (along +z)"},
      {"lift_time", &P::lift_time, R::NonNegative, "s", "Lift duration (minimum-jerk profile)"},
      {"hold_time", &P::hold_time, R::NonNegative, "s", "Hold duration"},
      {"shake_translation", &P::shake_translation, R::NonNegative, "m", "Shake translation amplitude"},
      {"shake_rotation", &P::shake_rotation, R::NonNegative, "rad", "Shake rotation amplitude"},
      {"shake_frequency", &P::shake_frequency, R::Positive, "Hz", "Shake frequency"},
      {"shake_cycles", &P::shake_cycles, R::NonNegative, "", "Shake cycles per axis (0 = no shake)"},
      {"max_slip", &P::max_slip, R::Positive, "m",
       "Success: object moved less than this relative to the wrist"},
      {"min_pads", &P::min_pads, R::Positive, "",
       "Success: at least this many pads touch the object at the end"},
      {"penetration_tolerance", &P::penetration_tolerance, R::NonNegative, "m",
       "Open gripper deeper than this in the object: infeasible"},
      {"touch_distance", &P::touch_distance, R::Positive, "m",
       "A pad touches the object when nearer than this"},
      {"drop_distance", &P::drop_distance, R::Positive, "m",
       "Object this far from its grasped pose: dropped"},
      {"sphere_radius", &P::sphere_radius, R::NonNegative, "m",
       "Cloud approximation: sphere radius (0 = the point spacing)"},
  };
  return fields;
}

PhysicsParams resolve_drive(PhysicsParams params, const GripperModel& gripper) {
  // Only 0 means "the gripper's": NaN or a negative value stays and fails check().
  if (params.finger_force == 0) params.finger_force = gripper.force.value_or(kDefaultFingerForce);
  if (params.close_speed == 0) params.close_speed = gripper.close_speed.value_or(kDefaultCloseSpeed);
  return params;
}

void check(const PhysicsParams& p) {
  const char* g = "PhysicsParams";
  require_fields(p, physics_param_fields(), g);
  require_parameter(p.timestep <= 0.01, g, "timestep", "<= 0.01 s", p.timestep);
  require_parameter(p.lift_height == 0 || p.lift_time > 0, g, "lift_time", "> 0 when lift_height > 0",
                    p.lift_time);
}

}  // namespace graspmap
