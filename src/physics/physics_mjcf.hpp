#pragma once
// The MJCF text of one physics trial, generated in memory (docs/validation.md, "Trial protocol
// and physics model"). Private to the library; src/physics/physics_trial.cpp compiles it.
#include <string>
#include <vector>

#include "graspmap/gripper.hpp"
#include "graspmap/physics.hpp"
#include "physics/physics_hull.hpp"

namespace graspmap::physics {

// Element names shared by the generator and the trial (fingers count from 1, like in prose).
inline const char* kObjectBody = "object";
inline const char* kWristBody = "wrist";
inline const char* kTableGeom = "table";                 // the object's table
inline const char* kGripperTableGeom = "table_gripper";  // the gripper's, penetration_tolerance lower
inline std::string finger_name(std::size_t i) { return "finger_" + std::to_string(i + 1); }
inline std::string pad_name(std::size_t i) { return "pad_" + std::to_string(i + 1); }
inline std::string link_name(std::size_t i) { return "link_" + std::to_string(i + 1); }

/// Mass and inertia of the wrist body. Its pose and velocity are overwritten before every step,
/// so these only make contact impulses move it negligibly within one step.
constexpr double kWristMass = 10.0;    // kg
constexpr double kWristInertia = 0.1;  // kg m^2, each principal axis

/// Contact softness (MuJoCo solref / solimp) of every object-gripper contact.
constexpr double kContactTimeConstant = 0.004;  // s (>= 2 timesteps at 2 ms)

/// Everything the MJCF needs that the caller derived: the convex pieces (hull vertices) and
/// the object's mass properties.
struct ObjectBody {
  std::vector<std::vector<Eigen::Vector3d>> hulls;  ///< vertices of each convex piece
  std::vector<Eigen::Vector3d> sphere_centers;
  double sphere_radius = 0;
  MassProperties mass;
};

/// The whole model as an MJCF document. `symmetric`: couple fingers 1 and 2 by an equality.
/// `params` has its drive resolved (resolve_drive). With a `table`, plane geoms with
/// table_friction that collide with the object and (penetration_tolerance lower) the gripper.
std::string make_mjcf(const ObjectBody& object, const GripperModel& gripper, bool symmetric,
                      const PhysicsParams& params, const std::optional<SupportPlane>& table);

}  // namespace graspmap::physics
