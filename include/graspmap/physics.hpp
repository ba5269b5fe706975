#pragma once
// Physics validation, step 1: one grasp trial in MuJoCo 2.2.2 (docs/validation.md).
// The constant part (PhysicsTrial: the generated mjModel) is shared by all threads; each thread
// owns a TrialWorkspace (its mjData), the Model/Data split used across the library.
// World frame = the map's object frame; gravity along -z of that frame, or along -normal of the
// table (the map's support plane) when the object rests on one.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "graspmap/gripper.hpp"
#include "graspmap/parameters.hpp"
#include "graspmap/support.hpp"

namespace graspmap {

/// Every constant of the trial protocol and of the physics model; defaults are the documented
/// protocol (docs/validation.md, "Trial protocol and physics model"). Each field is described
/// once more in physics_param_fields(), which drives check(), the stored parameters and the CLI.
struct PhysicsParams {
  double friction = 0.5;                 ///< Coulomb mu (tangential), the same as the measures use
  double torsional_friction = 0.002;     ///< torsional coefficient (m): spin torque <= this x normal force
  double finger_force = 0;               ///< squeeze force per finger (N); 0 = the gripper's `force`
                                         ///< (GripperModel::force), kDefaultFingerForce without one
  double close_speed = 0;                ///< free closing speed of each pad (m/s; sets the finger damping);
                                         ///< 0 = the gripper's `close_speed`, kDefaultCloseSpeed without one
  double finger_mass = 0.05;             ///< kg, each finger (pad + link)
  double finger_inertia = 1.0;           ///< kg, reflected drive inertia along the closing direction
                                         ///< (MuJoCo joint armature; raised to 2 x timestep x damping)
  double object_mass = 0.2;              ///< kg; inertia from the collision geometry, uniform density
  double hull_tolerance = 0.0005;        ///< m; collision hulls simplified to within this (0: exact)
  double timestep = 0.002;               ///< s
  double gravity = 9.81;                 ///< m/s^2, along -z of the object frame (-normal of a table)
  double table_friction = 0.5;           ///< Coulomb mu of the table against the object and the gripper
  double settle_time = 0.5;              ///< s; with a table, the object settles on it this long first
  double close_time_max = 1.0;           ///< s; the fingers must stall before this
  double stall_speed = 0.002;            ///< m/s; fingers stalled when every finger is slower than this
  double stall_time = 0.02;              ///< s; ... for this long without interruption
  double lift_height = 0.10;             ///< m, along +z
  double lift_time = 1.0;                ///< s (minimum-jerk profile)
  double hold_time = 1.0;                ///< s
  double shake_translation = 0.02;       ///< amplitude of the shake translations (m)
  double shake_rotation = 0.35;          ///< amplitude of the shake rotations (rad, ~20 degrees)
  double shake_frequency = 2.0;          ///< Hz
  int shake_cycles = 1;                  ///< cycles per axis (x, y, z translations, then rotations)
  double max_slip = 0.02;                ///< success: object moved less than this relative to the wrist (m)
  int min_pads = 2;                      ///< success: at least this many pads still touch the object
  double penetration_tolerance = 0.001;  ///< open gripper deeper than this in the object: infeasible (m)
  double touch_distance = 0.001;         ///< a pad "touches" the object when nearer than this (m)
  double drop_distance = 0.05;           ///< object this far from its grasped pose (wrist frame) with no
                                         ///< gripper contact: dropped, the trial stops early (m)
  double sphere_radius = 0;              ///< cloud approximation: sphere radius; 0 = the point spacing
                             ///< (read by the caller that builds the spheres, not by PhysicsTrial)
};

/// The drive used when neither PhysicsParams nor the gripper gives one.
constexpr double kDefaultFingerForce = 20.0;  // N
constexpr double kDefaultCloseSpeed = 0.1;    // m/s

/// `params` with finger_force and close_speed resolved: a value other than 0 in `params` wins (a
/// CLI flag; NaN or a negative value is kept for check() to refuse), else the gripper's `force` /
/// `close_speed`, else the defaults above.
PhysicsParams resolve_drive(PhysicsParams params, const GripperModel& gripper);

/// The field table of PhysicsParams (parameters.hpp), in declaration order.
const std::vector<ParamField<PhysicsParams>>& physics_param_fields();

/// Throws graspmap::Error "PhysicsParams::<field>: must be <range>, got <value>" for the first
/// field outside its range (and for a timestep over 0.01 s, or lift_time 0 with a lift).
void check(const PhysicsParams& params);

/// The object's collision geometry, in the map's object frame.
struct ObjectGeometry {
  /// Convex pieces (vertex lists; each piece is the convex hull of its vertices). PhysicsTrial
  /// takes the inertia from the exact hulls and collides with hulls simplified to hull_tolerance.
  std::vector<std::vector<Eigen::Vector3d>> hulls;
  /// Or, without a decomposition: one sphere per downsampled surface point.
  std::vector<Eigen::Vector3d> sphere_centers;
  double sphere_radius = 0;
  std::string source;  ///< what it was built from, for messages and outputs
};

/// Loads every *.obj/*.stl mesh in `dir` (sorted by name) as one convex piece, moving its
/// vertices by `object_from_input` and keeping those of its convex hull. Throws graspmap::Error
/// naming the folder (missing, not a folder, no meshes) or the file (unreadable, flat hull).
ObjectGeometry load_collision_hulls(const std::string& dir, const Eigen::Isometry3d& object_from_input);

/// One convex piece: the convex hull of the vertices of the mesh `mesh_file` (moved by
/// `object_from_input`). Exact for convex objects (cans, boxes); for a non-convex object it
/// fills every concavity. Throws graspmap::Error naming the file (not a mesh, unreadable, flat).
ObjectGeometry convex_hull_of_mesh(const std::string& mesh_file, const Eigen::Isometry3d& object_from_input);

/// Spheres of `radius` centred on the given surface points (object frame), thinned to a spacing
/// of `radius` so neighbours overlap (docs/validation.md gives the approximation error).
/// Throws graspmap::Error for no points or a radius that is not > 0.
ObjectGeometry spheres_from_points(const std::vector<Eigen::Vector3d>& points, double radius);
/// As above, with each kept centre moved `radius` inward along its outward unit normal, so the
/// spheres touch the surface from inside instead of thickening the object by `radius`.
ObjectGeometry spheres_from_points(const std::vector<Eigen::Vector3d>& points,
                                   const std::vector<Eigen::Vector3d>& normals, double radius);

/// The default collision model of a cloud (docs/validation.md, "The cloud's convex pieces"): an
/// approximate convex decomposition. Every point is copied inward along its outward unit normal
/// by `depth`, or by half the distance to where that inward ray leaves the object when nearer
/// (so a thin wall keeps its pieces inside it, and a one-sided scan gets volume behind it). The
/// points start as one piece, the convex hull of them and their copies; a piece whose hull
/// reaches more than `concavity` outside the surface (judged at samples of its faces against the
/// nearest point and its normal) is split in two by the plane through its centroid across its
/// longest principal axis (the halves share the points within concavity / 2 of it), the worst
/// first, until none does or there are `max_pieces`. Throws graspmap::Error for no
/// points, mismatched or non-unit normals, or a concavity / depth that is not > 0 and finite.
ObjectGeometry convex_pieces_from_points(const std::vector<Eigen::Vector3d>& points,
                                         const std::vector<Eigen::Vector3d>& normals, double concavity,
                                         double depth, int max_pieces = 64);

enum class TrialOutcome {
  Success,
  Infeasible,      ///< the open gripper already penetrates the object
  NoGrasp,         ///< fewer than min_pads pads touch after closing
  DroppedLift,     ///< lost during the lift
  DroppedHold,     ///< lost during the hold
  DroppedShake,    ///< lost during the shake
  Slipped,         ///< still held, but moved more than max_slip relative to the wrist
  TableCollision,  ///< the open gripper already penetrates the table
};
/// "success", "infeasible", "no_grasp", "dropped_lift", "dropped_hold", "dropped_shake", "slipped",
/// "table_collision"
const char* to_string(TrialOutcome outcome);

struct TrialResult {
  TrialOutcome outcome = TrialOutcome::Infeasible;
  bool success() const { return outcome == TrialOutcome::Success; }
  /// The open gripper could be placed (neither infeasible nor table_collision): a grasp was tried.
  bool feasible() const {
    return outcome != TrialOutcome::Infeasible && outcome != TrialOutcome::TableCollision;
  }
  double slip = 0;          ///< object displacement relative to the wrist at the end (m)
  int pads_in_contact = 0;  ///< pads touching the object at the end
  double sim_time = 0;      ///< simulated seconds
  std::string detail;       ///< one line for the failure reason (empty on success)
};

/// Optional trajectory of a trial, sampled every `stride` steps (object frame).
struct TrialRecord {
  int stride = 10;
  std::vector<double> time;
  std::vector<std::string> phase;                  ///< "close", "lift", "hold", "shake"
  std::vector<Eigen::Isometry3d> object;           ///< object body pose
  std::vector<Eigen::Isometry3d> wrist;            ///< wrist pose
  std::vector<std::vector<Eigen::Vector3d>> pads;  ///< each pad's contact-face centre
};

/// Per-thread scratch (owns one mjData, made on first use by PhysicsTrial::run).
class TrialWorkspace {
 public:
  TrialWorkspace();
  ~TrialWorkspace();
  TrialWorkspace(TrialWorkspace&&) noexcept;
  TrialWorkspace& operator=(TrialWorkspace&&) noexcept;

 private:
  friend class PhysicsTrial;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The constant part: the MJCF generated in memory (mjVFS) from the object geometry and the
/// gripper model, compiled once. Throws graspmap::Error with MuJoCo's message when compiling fails.
/// With a `table` (a plane in the object frame, e.g. GraspMap::support) the object rests on it
/// under gravity: it is settled once here, without the gripper, for settle_time, and every trial
/// starts from that state; the table collides with the object and the gripper.
class PhysicsTrial {
 public:
  PhysicsTrial(const ObjectGeometry& object, const GripperModel& gripper, const PhysicsParams& params,
               const std::optional<SupportPlane>& table = std::nullopt);
  ~PhysicsTrial();

  /// Runs the protocol with the open gripper's wrist at `object_from_wrist`. Deterministic;
  /// safe to call concurrently with distinct workspaces.
  TrialResult run(const Eigen::Isometry3d& object_from_wrist, TrialWorkspace& workspace,
                  TrialRecord* record = nullptr) const;

  const std::string& mjcf() const;  ///< the generated model, for inspection
  /// The parameters as used: finger_force and close_speed resolved (resolve_drive).
  const PhysicsParams& params() const { return params_; }
  const std::optional<SupportPlane>& table() const { return table_; }
  /// With a table: the object's pose after settling (object frame), else the identity.
  const Eigen::Isometry3d& settled_pose() const;

 private:
  PhysicsParams params_;
  std::optional<SupportPlane> table_;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspmap
