// One grasp trial in MuJoCo 2.2.2 (include/graspmap/physics.hpp; the protocol and the model are
// described in docs/validation.md, "Trial protocol and physics model").
//
// The mjModel is compiled once from MJCF generated in memory (src/physics/physics_mjcf.cpp) and never
// changed afterwards; every trial runs on the workspace's own mjData, reset first, so a trial's
// result depends on its inputs only (any thread count gives the same results).
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>
#include <utility>

#include "common/parameter_check.hpp"
#include "geometry/convex_solid.hpp"
#include "graspmap/error.hpp"
#include "graspmap/physics.hpp"
#include "gripper/gripper_geometry.hpp"
#include "physics/physics_mjcf.hpp"
#include "physics/physics_overlap.hpp"

namespace graspmap {

namespace {

void quiet_mujoco_warning(const char*) {}

/// MuJoCo's default warning handler writes MUJOCO_LOG.TXT into the working directory. The
/// trial reads mjData's warning counters instead, so a silent handler is installed once, and
/// only when the program has not installed its own.
void install_quiet_warning_handler() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!mju_user_warning) mju_user_warning = quiet_mujoco_warning;
  });
}

std::string one_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  std::string out;
  for (char c : s) {
    if (c == '\n') {
      if (!out.empty() && out.back() != ' ') out += "; ";
    } else {
      out += c;
    }
  }
  return out;
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}
std::string mm(double metres) { return fixed(metres * 1000, 1) + " mm"; }
std::string cm(double metres) { return fixed(metres * 100, 1) + " cm"; }

// Minimum-jerk profile s(tau) on [0, 1] and its derivative ds/dtau.
double min_jerk(double t) { return t * t * t * (10 - 15 * t + 6 * t * t); }
double min_jerk_rate(double t) { return 30 * t * t * (1 - t) * (1 - t); }

// One shake cycle: p(phi) = (sin phi - sin(2 phi) / 2) / (3 sqrt(3) / 4), phi in [0, 2 pi].
// p, dp/dphi and d2p/dphi2 vanish at both ends (smooth start and stop), and |p| peaks at 1.
constexpr double kShakeNorm = 1.299038105676658;  // 3 sqrt(3) / 4
double shake_profile(double phi) { return (std::sin(phi) - 0.5 * std::sin(2 * phi)) / kShakeNorm; }
double shake_rate(double phi) { return (std::cos(phi) - std::cos(2 * phi)) / kShakeNorm; }

enum class Phase { Close, Lift, Hold, Shake };
const char* phase_name(Phase p) {
  switch (p) {
    case Phase::Close:
      return "close";
    case Phase::Lift:
      return "lift";
    case Phase::Hold:
      return "hold";
    case Phase::Shake:
      return "shake";
  }
  return "";
}
TrialOutcome dropped(Phase p) {
  switch (p) {
    case Phase::Lift:
      return TrialOutcome::DroppedLift;
    case Phase::Hold:
      return TrialOutcome::DroppedHold;
    default:
      return TrialOutcome::DroppedShake;
  }
}

/// The wrist's prescribed state: pose, linear velocity of its origin and angular velocity,
/// both in the world (object) frame.
struct WristState {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular = Eigen::Vector3d::Zero();
};

// What a geom is, for reading contacts.
enum class Role : int { Other = 0, Object, Palm, Pad, Link };

/// The compiled model and what the trial looks up in it.
struct TrialModel {
  std::shared_ptr<const mjModel> model;
  std::string mjcf;
  MassProperties mass;
  std::vector<Finger> fingers;
  double tcp_offset = 0;
  int object_body = -1;
  int object_qpos = 0, wrist_qpos = 0, wrist_dof = 0;
  std::vector<int> finger_qpos, finger_dof;
  std::vector<Role> role;      // per geom
  std::vector<int> finger_of;  // per geom: finger index of a pad or link, else -1
  // The placement test's exact geometry (MuJoCo's own depth is not: src/physics/physics_overlap.hpp).
  std::vector<physics::ConvexPolytope> polytopes;  // the collision hulls (simplified, as collided)
  std::vector<Eigen::Vector3d> sphere_centers;
  double sphere_radius = 0;
  struct GripperBox {
    Eigen::Isometry3d wrist_from_box;  // box frame (centred) in the wrist frame
    Eigen::Vector3d half;
    std::string label;
  };
  std::vector<GripperBox> gripper_boxes;  // palm, then each finger's pad and link, open
  // The table (object frame, unit normal) and "up": its normal, or +z without a table.
  std::optional<SupportPlane> table;
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  // The object's state at the start of every trial: at rest at the origin, or settled on the table.
  std::array<mjtNum, 7> object_qpos0 = {0, 0, 0, 1, 0, 0, 0};
  std::array<mjtNum, 6> object_qvel0 = {0, 0, 0, 0, 0, 0};
  Eigen::Isometry3d settled = Eigen::Isometry3d::Identity();
};

}  // namespace

// ---------------------------------------------------------------------------------------------

struct PhysicsTrial::Impl : TrialModel {};

struct TrialWorkspace::Impl {
  std::shared_ptr<const mjModel> model;  // keeps the model alive as long as `data` refers to it
  mjData* data = nullptr;
  ~Impl() {
    if (data) mj_deleteData(data);
  }
};

TrialWorkspace::TrialWorkspace() : impl_(std::make_unique<Impl>()) {}
TrialWorkspace::~TrialWorkspace() = default;
TrialWorkspace::TrialWorkspace(TrialWorkspace&&) noexcept = default;
TrialWorkspace& TrialWorkspace::operator=(TrialWorkspace&&) noexcept = default;

PhysicsTrial::~PhysicsTrial() = default;
const std::string& PhysicsTrial::mjcf() const { return impl_->mjcf; }
const Eigen::Isometry3d& PhysicsTrial::settled_pose() const { return impl_->settled; }

namespace {
void settle_on_table(TrialModel& model, const PhysicsParams& params);
}

PhysicsTrial::PhysicsTrial(const ObjectGeometry& object, const GripperModel& gripper,
                           const PhysicsParams& params, const std::optional<SupportPlane>& table)
    : params_(resolve_drive(params, gripper)), impl_(std::make_unique<Impl>()) {
  check(params_);
  if (table) {
    const double n = table->normal.norm();
    if (!(n > 0.5 && n < 2.0) || !table->normal.allFinite() || !std::isfinite(table->offset))
      throw Error("physics trial: the table plane needs a finite unit normal and offset");
    table_ = SupportPlane{table->normal / n, table->offset / n};
  }
  const std::string what = object.source.empty() ? std::string("object") : "'" + object.source + "'";
  if (object.hulls.empty() && object.sphere_centers.empty())
    throw Error("physics trial for " + what + ": the object geometry has no hulls and no spheres");
  if (!object.sphere_centers.empty())
    require_parameter(object.sphere_radius > 0 && std::isfinite(object.sphere_radius), "ObjectGeometry",
                      "sphere_radius", "> 0 when there are spheres", object.sphere_radius);
  if (gripper.fingers.empty()) throw Error("physics trial: gripper '" + gripper.name + "' has no fingers");
  if (std::size_t(params_.min_pads) > gripper.fingers.size())
    throw Error("PhysicsParams::min_pads: must be <= the " + std::to_string(gripper.fingers.size()) +
                " fingers of gripper '" + gripper.name + "', got " + std::to_string(params_.min_pads));

  // Convex pieces (hull vertices only) and the object's inertia: uniform density over the
  // pieces; for a sphere set, over the convex hull of the centres (equal point masses when flat).
  physics::ObjectBody body;
  std::vector<ConvexSolid> solids;
  for (std::size_t h = 0; h < object.hulls.size(); ++h) {
    ConvexSolid solid, simplified;
    if (!convex_solid(object.hulls[h], solid) ||
        !convex_solid(object.hulls[h], simplified, params_.hull_tolerance))
      throw Error("physics trial for " + what + ": hull " + std::to_string(h) + " is flat or degenerate (" +
                  std::to_string(object.hulls[h].size()) + " vertices)");
    impl_->polytopes.push_back(physics::make_polytope(simplified));
    body.hulls.push_back(std::move(simplified.vertices));  // collision: the simplified hull
    solids.push_back(std::move(solid));                    // inertia: the exact one
  }
  body.sphere_centers = object.sphere_centers;
  body.sphere_radius = object.sphere_radius;
  if (!solids.empty()) {
    body.mass = uniform_mass(solids, params_.object_mass);
  } else {
    ConvexSolid solid;
    body.mass = convex_solid(object.sphere_centers, solid)
                    ? uniform_mass({solid}, params_.object_mass)
                    : sphere_set_mass(object.sphere_centers, object.sphere_radius, params_.object_mass);
  }
  impl_->mass = body.mass;

  const GripperGeometry geometry(gripper);
  impl_->sphere_centers = object.sphere_centers;
  impl_->sphere_radius = object.sphere_radius;
  const auto add_box = [&](const Eigen::Isometry3d& frame, const LocalBox& box, std::string label) {
    if (!((box.hi - box.lo).minCoeff() > 0)) return;
    TrialModel::GripperBox b;
    b.wrist_from_box = frame * Eigen::Translation3d(box.center());
    b.half = 0.5 * (box.hi - box.lo);
    b.label = std::move(label);
    impl_->gripper_boxes.push_back(std::move(b));
  };
  add_box(Eigen::Isometry3d::Identity(), geometry.palm, "palm");
  for (std::size_t i = 0; i < geometry.fingers.size(); ++i) {
    add_box(geometry.fingers[i].wrist_from_local, geometry.fingers[i].pad, "pad " + std::to_string(i + 1));
    add_box(geometry.fingers[i].wrist_from_local, geometry.fingers[i].link, "link " + std::to_string(i + 1));
  }
  impl_->table = table_;
  if (table_) impl_->up = table_->normal;
  impl_->mjcf = physics::make_mjcf(body, gripper, geometry.symmetric, params_, table_);
  impl_->fingers = gripper.fingers;
  impl_->tcp_offset = gripper.tcp_offset;

  // Compile from memory: the MJCF is the only file of a virtual file system.
  install_quiet_warning_handler();
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* file = "graspmap_trial.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file, int(impl_->mjcf.size())) != 0)
    throw Error("physics trial for " + what + ": cannot create the in-memory MJCF file");
  const int index = mj_findFileVFS(vfs.get(), file);
  std::memcpy(vfs->filedata[index], impl_->mjcf.data(), impl_->mjcf.size());
  char error[1024] = "";
  mjModel* m = nullptr;
  {
    // mj_loadXML keeps the last parsed model in process-wide state (for mj_saveLastXML):
    // one compilation at a time.
    static std::mutex compile_mutex;
    std::lock_guard<std::mutex> lock(compile_mutex);
    m = mj_loadXML(file, vfs.get(), error, int(sizeof error));
  }
  mj_deleteVFS(vfs.get());
  if (!m) throw Error("physics trial for " + what + ": MuJoCo cannot compile the model: " + one_line(error));
  impl_->model =
      std::shared_ptr<const mjModel>(m, [](const mjModel* p) { mj_deleteModel(const_cast<mjModel*>(p)); });

  Impl& I = *impl_;
  I.object_body = mj_name2id(m, mjOBJ_BODY, physics::kObjectBody);
  const int object_joint = mj_name2id(m, mjOBJ_JOINT, physics::kObjectBody);
  const int wrist_joint = mj_name2id(m, mjOBJ_JOINT, physics::kWristBody);
  I.object_qpos = m->jnt_qposadr[object_joint];
  I.wrist_qpos = m->jnt_qposadr[wrist_joint];
  I.wrist_dof = m->jnt_dofadr[wrist_joint];
  for (std::size_t i = 0; i < gripper.fingers.size(); ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, physics::finger_name(i).c_str());
    I.finger_qpos.push_back(m->jnt_qposadr[j]);
    I.finger_dof.push_back(m->jnt_dofadr[j]);
  }
  I.role.assign(std::size_t(m->ngeom), Role::Other);
  I.finger_of.assign(std::size_t(m->ngeom), -1);
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_bodyid[g] == I.object_body) I.role[std::size_t(g)] = Role::Object;
  const int palm = mj_name2id(m, mjOBJ_GEOM, "palm");
  I.role[std::size_t(palm)] = Role::Palm;
  for (std::size_t i = 0; i < gripper.fingers.size(); ++i) {
    const int pad = mj_name2id(m, mjOBJ_GEOM, physics::pad_name(i).c_str());
    I.role[std::size_t(pad)] = Role::Pad;
    I.finger_of[std::size_t(pad)] = int(i);
    const int link = mj_name2id(m, mjOBJ_GEOM, physics::link_name(i).c_str());
    if (link >= 0) {
      I.role[std::size_t(link)] = Role::Link;
      I.finger_of[std::size_t(link)] = int(i);
    }
  }
  if (table_) settle_on_table(I, params_);
}

// ---------------------------------------------------------------------------------------------

namespace {

/// The state of one running trial: the model, the workspace's data and what was measured.
class TrialRun {
 public:
  TrialRun(const TrialModel& trial, const PhysicsParams& params, mjData* d, TrialRecord* record)
      : I_(trial), p_(params), m_(trial.model.get()), d_(d), record_(record) {}

  TrialResult run(const Eigen::Isometry3d& object_from_wrist);
  /// The object alone on the table (the gripper far above it) for settle_time, from rest at the
  /// origin: returns its final state (qpos, qvel).
  std::pair<std::array<mjtNum, 7>, std::array<mjtNum, 6>> settle();

 private:
  struct Contacts {
    std::vector<char> pad;  // per finger: its pad touches the object
    int pads = 0;
    bool any = false;  // any gripper geom touches the object
  };

  void set_wrist(const WristState& w);
  void apply_weight() {
    const Eigen::Vector3d weight = -I_.mass.mass * p_.gravity * I_.up;
    for (int k = 0; k < 3; ++k) d_->xfrc_applied[6 * I_.object_body + k] = weight[k];
  }
  /// The placement test: the detail of the open gripper penetrating the table or the object
  /// deeper than penetration_tolerance (empty when it does not), and which.
  std::string placement(const Eigen::Isometry3d& object_from_wrist, TrialOutcome* outcome) const;
  Eigen::Isometry3d body_pose(int qpos) const;
  Contacts contacts() const;
  Eigen::Isometry3d object_in_wrist() const {
    return body_pose(I_.wrist_qpos).inverse() * body_pose(I_.object_qpos);
  }
  /// Object displacement relative to the wrist since the fingers closed (0 before).
  double slip() const {
    return grasped_ ? (object_in_wrist().translation() - reference_.translation()).norm() : 0.0;
  }
  void record(Phase phase);
  /// One step with the wrist at `w`; false when MuJoCo had to reset the simulation.
  bool step(Phase phase, const WristState& w);
  /// Runs the wrist motion `motion(t)` for `duration`; false when the object was lost (no
  /// contact and farther than drop_distance from its grasped pose) or MuJoCo reset the state.
  template <class Motion>
  bool move(Phase phase, double duration, Motion motion);
  TrialResult finish(TrialOutcome outcome, std::string detail);

  const TrialModel& I_;
  const PhysicsParams& p_;
  const mjModel* m_;
  mjData* d_;
  TrialRecord* record_;
  long long steps_ = 0;
  Eigen::Isometry3d reference_ = Eigen::Isometry3d::Identity();  // object in the wrist after closing
  bool grasped_ = false;                                         // reference_ is set
};

void TrialRun::set_wrist(const WristState& w) {
  mjtNum* q = d_->qpos + I_.wrist_qpos;
  const Eigen::Quaterniond r(w.pose.linear());
  for (int k = 0; k < 3; ++k) q[k] = w.pose.translation()[k];
  q[3] = r.w(), q[4] = r.x(), q[5] = r.y(), q[6] = r.z();
  // Free joint velocity: linear velocity of the body origin in the world frame, then the
  // angular velocity in the body frame.
  const Eigen::Vector3d local = w.pose.linear().transpose() * w.angular;
  mjtNum* v = d_->qvel + I_.wrist_dof;
  for (int k = 0; k < 3; ++k) v[k] = w.linear[k], v[3 + k] = local[k];
}

Eigen::Isometry3d TrialRun::body_pose(int qpos) const {
  const mjtNum* q = d_->qpos + qpos;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(q[0], q[1], q[2]);
  T.linear() = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
  return T;
}

TrialRun::Contacts TrialRun::contacts() const {
  Contacts c;
  c.pad.assign(I_.fingers.size(), 0);
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& con = d_->contact[i];
    Role r1 = I_.role[std::size_t(con.geom1)], r2 = I_.role[std::size_t(con.geom2)];
    int gripper_geom = con.geom2;
    if (r2 == Role::Object) std::swap(r1, r2), gripper_geom = con.geom1;
    if (r1 != Role::Object || r2 == Role::Object || r2 == Role::Other) continue;
    if (con.dist >= p_.touch_distance) continue;
    c.any = true;
    if (r2 == Role::Pad) c.pad[std::size_t(I_.finger_of[std::size_t(gripper_geom)])] = 1;
  }
  for (char t : c.pad) c.pads += t;
  return c;
}

void TrialRun::record(Phase phase) {
  if (!record_ || steps_ % record_->stride != 0) return;
  record_->time.push_back(d_->time);
  record_->phase.push_back(phase_name(phase));
  const Eigen::Isometry3d wrist = body_pose(I_.wrist_qpos);
  record_->object.push_back(body_pose(I_.object_qpos));
  record_->wrist.push_back(wrist);
  std::vector<Eigen::Vector3d> pads;
  for (std::size_t i = 0; i < I_.fingers.size(); ++i) {
    const Finger& f = I_.fingers[i];
    pads.push_back(wrist * (f.pad_center + f.closing.normalized() * d_->qpos[I_.finger_qpos[i]]));
  }
  record_->pads.push_back(std::move(pads));
}

bool TrialRun::step(Phase phase, const WristState& w) {
  set_wrist(w);
  record(phase);
  const int resets = d_->warning[mjWARN_BADQACC].number;
  mj_step(m_, d_);
  ++steps_;
  return d_->warning[mjWARN_BADQACC].number == resets;
}

TrialResult TrialRun::finish(TrialOutcome outcome, std::string detail) {
  TrialResult r;
  r.outcome = outcome;
  r.slip = slip();
  r.pads_in_contact = contacts().pads;
  r.sim_time = d_->time;
  r.detail = outcome == TrialOutcome::Success ? std::string() : std::move(detail);
  return r;
}

template <class Motion>
bool TrialRun::move(Phase phase, double duration, Motion motion) {
  const long long n = std::llround(duration / p_.timestep);
  for (long long k = 0; k < n; ++k) {
    if (!step(phase, motion(double(k) * p_.timestep))) return false;
    const Contacts c = contacts();
    if (!c.any && slip() > p_.drop_distance) return false;
  }
  return true;
}

std::string TrialRun::placement(const Eigen::Isometry3d& object_from_wrist, TrialOutcome* outcome) const {
  std::vector<physics::OrientedBox> boxes;  // in the world (= map object) frame
  for (const TrialModel::GripperBox& b : I_.gripper_boxes) {
    const Eigen::Isometry3d pose = object_from_wrist * b.wrist_from_box;
    physics::OrientedBox box;
    box.center = pose.translation();
    box.axes = pose.linear();
    box.half = b.half;
    boxes.push_back(box);
  }
  const auto deepest = [&](const auto& depth_of) {
    std::pair<double, std::size_t> d{-std::numeric_limits<double>::infinity(), 0};
    for (std::size_t i = 0; i < boxes.size(); ++i)
      if (const double depth = depth_of(boxes[i]); depth > d.first) d = {depth, i};  // the first deepest
    return d;
  };
  if (I_.table) {
    const auto [depth, i] =
        deepest([&](const physics::OrientedBox& b) { return physics::penetration_depth(b, *I_.table); });
    if (depth > p_.penetration_tolerance) {
      *outcome = TrialOutcome::TableCollision;
      return "the open gripper's " + I_.gripper_boxes[i].label + " is " + mm(depth) +
             " below the table (penetration_tolerance " + mm(p_.penetration_tolerance) + ")";
    }
  }
  // The object's collision geometry is in its body frame, which has settled on a table.
  const Eigen::Isometry3d body_from_world = I_.settled.inverse();
  const auto [depth, i] = deepest([&](physics::OrientedBox b) {
    b.center = body_from_world * b.center;
    b.axes = body_from_world.linear() * b.axes;
    double d = -std::numeric_limits<double>::infinity();
    for (const physics::ConvexPolytope& poly : I_.polytopes)
      d = std::max(d, physics::penetration_depth(b, poly));
    for (const Eigen::Vector3d& c : I_.sphere_centers)
      d = std::max(d, physics::penetration_depth(b, c, I_.sphere_radius));
    return d;
  });
  if (depth > p_.penetration_tolerance) {
    *outcome = TrialOutcome::Infeasible;
    return "the open gripper's " + I_.gripper_boxes[i].label + " penetrates the object by " + mm(depth) +
           " (penetration_tolerance " + mm(p_.penetration_tolerance) + ")";
  }
  return {};
}

std::pair<std::array<mjtNum, 7>, std::array<mjtNum, 6>> TrialRun::settle() {
  mj_resetData(m_, d_);
  WristState away;  // far above the table, so that the gripper touches nothing
  away.pose.translation() = 100 * I_.up;
  apply_weight();
  const long long n = std::llround(p_.settle_time / p_.timestep);
  for (long long k = 0; k < n; ++k) {
    set_wrist(away);
    mj_step(m_, d_);
  }
  std::pair<std::array<mjtNum, 7>, std::array<mjtNum, 6>> state;
  std::copy_n(d_->qpos + I_.object_qpos, 7, state.first.begin());
  std::copy_n(d_->qvel + m_->jnt_dofadr[m_->body_jntadr[I_.object_body]], 6, state.second.begin());
  return state;
}

TrialResult TrialRun::run(const Eigen::Isometry3d& object_from_wrist) {
  mj_resetData(m_, d_);
  std::copy(I_.object_qpos0.begin(), I_.object_qpos0.end(), d_->qpos + I_.object_qpos);
  std::copy(I_.object_qvel0.begin(), I_.object_qvel0.end(),
            d_->qvel + m_->jnt_dofadr[m_->body_jntadr[I_.object_body]]);
  WristState start;
  start.pose = object_from_wrist;
  set_wrist(start);
  mj_forward(m_, d_);

  // Placement: the open gripper must not penetrate the table or the object deeper than the
  // tolerance, measured exactly on the collision geometry (MuJoCo's MPR depth overestimates it).
  TrialOutcome placed = TrialOutcome::Success;
  const std::string why = placement(object_from_wrist, &placed);
  if (!why.empty()) return finish(placed, why);
  if (I_.table) apply_weight();  // the object keeps resting on the table while the fingers close

  // Close: every finger pushes with finger_force until all are stalled for stall_time.
  for (int a = 0; a < m_->nu; ++a) d_->ctrl[a] = p_.finger_force;
  const long long close_steps = std::max<long long>(1, std::llround(p_.close_time_max / p_.timestep));
  const long long stall_steps = std::llround(p_.stall_time / p_.timestep);
  long long still = 0;
  bool stalled = false;
  for (long long k = 0; k < close_steps && !stalled; ++k) {
    if (!step(Phase::Close, start))
      return finish(TrialOutcome::NoGrasp, "the simulation became unstable while closing (MuJoCo reset it)");
    bool slow = true;
    for (int dof : I_.finger_dof) slow = slow && std::abs(d_->qvel[dof]) < p_.stall_speed;
    still = slow ? still + 1 : 0;
    stalled = still > stall_steps;
  }
  mj_forward(m_, d_);  // contacts of the closed state
  const Contacts closed = contacts();
  reference_ = object_in_wrist();
  grasped_ = true;
  if (closed.pads < p_.min_pads)
    return finish(TrialOutcome::NoGrasp,
                  std::to_string(closed.pads) + " of " + std::to_string(I_.fingers.size()) +
                      " pads touch the object after closing (min_pads " + std::to_string(p_.min_pads) + ")" +
                      (stalled ? "" : ", fingers still moving at close_time_max"));

  // Gravity on (without a table): the object's weight as an external force at its centre of mass.
  apply_weight();

  const auto lost = [&](Phase phase) {
    const bool unstable = d_->warning[mjWARN_BADQACC].number > 0;
    return finish(dropped(phase), unstable ? std::string("the simulation became unstable during the ") +
                                                 phase_name(phase) + " (MuJoCo reset it)"
                                           : std::string("the object fell during the ") + phase_name(phase) +
                                                 " at t = " + fixed(d_->time, 2) + " s (" + cm(slip()) +
                                                 " from its grasped pose, no contact)");
  };
  const auto held_after = [&](Phase phase, std::string* detail) {
    const int pads = contacts().pads;
    if (pads >= p_.min_pads) return true;
    *detail = "only " + std::to_string(pads) + " of " + std::to_string(I_.fingers.size()) +
              " pads touch the object at the end of the " + phase_name(phase) + " (min_pads " +
              std::to_string(p_.min_pads) + ")";
    return false;
  };
  std::string detail;

  // Lift up (+z, or the table's normal) with a minimum-jerk profile.
  const double h = p_.lift_height, T = p_.lift_time;
  const auto lift = [&](double t) {
    WristState w;
    const double tau = std::clamp(t / T, 0.0, 1.0);
    w.pose = Eigen::Translation3d(h * min_jerk(tau) * I_.up) * object_from_wrist;
    w.linear = h / T * min_jerk_rate(tau) * I_.up;
    return w;
  };
  if (h > 0 && !move(Phase::Lift, T, lift)) return lost(Phase::Lift);
  mj_forward(m_, d_);
  if (!held_after(Phase::Lift, &detail)) return finish(TrialOutcome::DroppedLift, detail);

  // Hold still.
  WristState lifted;
  lifted.pose = Eigen::Translation3d(h * I_.up) * object_from_wrist;
  if (!move(Phase::Hold, p_.hold_time, [&](double) { return lifted; })) return lost(Phase::Hold);
  mj_forward(m_, d_);
  if (!held_after(Phase::Hold, &detail)) return finish(TrialOutcome::DroppedHold, detail);

  // Shake: translations along x, y, z, then rotations about x, y, z through the TCP (object
  // frame axes), shake_cycles cycles each.
  const double omega = 2 * M_PI * p_.shake_frequency;
  const double axis_time = p_.shake_cycles / p_.shake_frequency;
  const Eigen::Vector3d tcp = lifted.pose * Eigen::Vector3d(0, 0, I_.tcp_offset);
  for (int axis = 0; axis < 6; ++axis) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(axis % 3);
    const bool rotate = axis >= 3;
    const double amplitude = rotate ? p_.shake_rotation : p_.shake_translation;
    if (amplitude == 0 || p_.shake_cycles == 0) continue;
    const auto shake = [&](double t) {
      WristState w;
      const double phi = std::min(omega * t, 2 * M_PI * p_.shake_cycles);
      const double a = amplitude * shake_profile(phi), rate = amplitude * omega * shake_rate(phi);
      if (!rotate) {
        w.pose = Eigen::Translation3d(a * e) * lifted.pose;
        w.linear = rate * e;
      } else {
        const Eigen::Matrix3d R = Eigen::AngleAxisd(a, e).toRotationMatrix();
        w.pose.linear() = R * lifted.pose.linear();
        w.pose.translation() = tcp + R * (lifted.pose.translation() - tcp);
        w.angular = rate * e;
        w.linear = w.angular.cross(w.pose.translation() - tcp);
      }
      return w;
    };
    if (!move(Phase::Shake, axis_time, shake)) return lost(Phase::Shake);
  }
  // Back at the lifted pose, at rest: the final checks.
  set_wrist(lifted);
  mj_forward(m_, d_);
  if (!held_after(Phase::Shake, &detail)) return finish(TrialOutcome::DroppedShake, detail);
  const double s = slip();
  if (s > p_.max_slip)
    return finish(TrialOutcome::Slipped,
                  "the object moved " + cm(s) + " relative to the wrist (max_slip " + cm(p_.max_slip) + ")");
  return finish(TrialOutcome::Success, "");
}

void settle_on_table(TrialModel& model, const PhysicsParams& params) {
  mjData* d = mj_makeData(model.model.get());
  if (!d) throw Error("physics trial: MuJoCo cannot allocate its data (mj_makeData failed)");
  TrialRun run(model, params, d, nullptr);
  std::tie(model.object_qpos0, model.object_qvel0) = run.settle();
  mj_deleteData(d);
  const auto& q = model.object_qpos0;
  model.settled.translation() = Eigen::Vector3d(q[0], q[1], q[2]);
  model.settled.linear() = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
}

}  // namespace

TrialResult PhysicsTrial::run(const Eigen::Isometry3d& object_from_wrist, TrialWorkspace& workspace,
                              TrialRecord* record) const {
  if (!workspace.impl_) workspace.impl_ = std::make_unique<TrialWorkspace::Impl>();
  TrialWorkspace::Impl& w = *workspace.impl_;
  if (w.model != impl_->model) {  // first use, or a workspace used with another trial before
    if (w.data) mj_deleteData(w.data);
    w.data = nullptr;
    w.model = impl_->model;
    w.data = mj_makeData(w.model.get());
    if (!w.data) throw Error("physics trial: MuJoCo cannot allocate its data (mj_makeData failed)");
  }
  if (record) {
    if (record->stride < 1)
      throw Error("TrialRecord: 'stride' must be >= 1, got " + std::to_string(record->stride));
    const int stride = record->stride;
    *record = TrialRecord{};
    record->stride = stride;
  }
  TrialRun trial(*impl_, params_, w.data, record);
  return trial.run(object_from_wrist);
}

}  // namespace graspmap
