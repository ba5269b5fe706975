// MJCF generation for the physics trial (src/physics/physics_mjcf.hpp). Every number is written with
// 10 significant digits, so the text (and the compiled model) depends on the inputs only.
#include "physics/physics_mjcf.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>

#include "gripper/gripper_geometry.hpp"

namespace graspmap::physics {
namespace {

std::string num(double v) { return fmt::format("{:.10g}", v); }
std::string vec(const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }
std::string quat(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);  // MuJoCo order: w x y z
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}

/// A box geom given by a LocalBox in a frame placed by `frame` (in the parent body frame).
std::string box_geom(const char* indent, const std::string& name, const Eigen::Isometry3d& frame,
                     const LocalBox& box) {
  const Eigen::Vector3d half = 0.5 * (box.hi - box.lo);
  return fmt::format(
      "{}<geom class=\"gripper\" name=\"{}\" type=\"box\" pos=\"{}\" quat=\"{}\" size=\"{}\"/>\n", indent,
      name, vec(frame * box.center()), quat(frame.linear()), vec(half));
}

}  // namespace

std::string make_mjcf(const ObjectBody& object, const GripperModel& gripper, bool symmetric,
                      const PhysicsParams& params, const std::optional<SupportPlane>& table) {
  const GripperGeometry geometry(gripper);
  const double timeconst = std::max(kContactTimeConstant, 2 * params.timestep);
  const std::string friction = num(params.friction) + " " + num(params.torsional_friction) + " 0";
  const std::string contact = fmt::format(
      "condim=\"4\" friction=\"{}\" margin=\"{}\" gap=\"{}\" solref=\"{} 1\" solimp=\"0.95 0.99 0.001\"",
      friction, num(params.touch_distance), num(params.touch_distance), num(timeconst));

  // Contact list and constraint rows: the gripper's few geoms against every object geom near it.
  const std::size_t object_geoms = object.hulls.size() + object.sphere_centers.size();
  // A table adds up to a few contacts per object geom that rests on it.
  const std::size_t nconmax = std::min<std::size_t>(4000, 200 + (table ? 6 : 2) * object_geoms);
  const std::size_t njmax = std::min<std::size_t>(2000, 4 * nconmax);

  std::string x;
  x += "<mujoco model=\"graspmap_trial\">\n";
  x += "  <compiler autolimits=\"true\" angle=\"radian\" inertiafromgeom=\"auto\"/>\n";
  x += fmt::format(
      "  <option timestep=\"{}\" gravity=\"0 0 0\" integrator=\"Euler\" cone=\"elliptic\" impratio=\"10\" "
      "solver=\"Newton\" iterations=\"50\" tolerance=\"1e-8\">\n"
      "    <flag multiccd=\"enable\"/>\n"
      "  </option>\n",
      num(params.timestep));
  x += fmt::format("  <size nconmax=\"{}\" njmax=\"{}\"/>\n", nconmax, njmax);
  x += "  <default>\n";
  x += "    <default class=\"object\"><geom contype=\"1\" conaffinity=\"2\" " + contact + "/></default>\n";
  x += "    <default class=\"gripper\"><geom contype=\"2\" conaffinity=\"1\" " + contact + "/></default>\n";
  x += "  </default>\n";

  if (!object.hulls.empty()) {
    x += "  <asset>\n";
    for (std::size_t h = 0; h < object.hulls.size(); ++h) {
      x += fmt::format("    <mesh name=\"hull_{}\" vertex=\"", h);
      for (std::size_t i = 0; i < object.hulls[h].size(); ++i) {
        if (i) x += ' ';
        x += vec(object.hulls[h][i]);
      }
      x += "\"/>\n";
    }
    x += "  </asset>\n";
  }

  x += "  <worldbody>\n";
  if (table) {
    // The table: two planes, each with its z along the normal and the higher priority, so that
    // its friction (and condim 3: no torsional friction) is used in its contacts. The object
    // meets the plane itself (contype 2 against its conaffinity 2); the gripper meets it
    // penetration_tolerance lower (contype 1 against its conaffinity 1), the tolerance of the
    // placement test: a gripper within it is not jammed against the table by its prescribed
    // wrist, as a gripper within it is not against the object.
    const Eigen::Vector3d n = table->normal.normalized();
    const Eigen::Matrix3d r =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n).toRotationMatrix();
    const auto plane = [&](const char* name, int contype, double depth) {
      const Eigen::Vector3d pos = (-(table->offset + depth) * n).array() + 0.0;  // + 0.0: no "-0"
      return fmt::format(
          "    <geom name=\"{}\" type=\"plane\" size=\"0 0 1\" pos=\"{}\" quat=\"{}\" contype=\"{}\" "
          "conaffinity=\"0\" priority=\"1\" condim=\"3\" friction=\"{} 0 0\" margin=\"{}\" gap=\"{}\" "
          "solref=\"{} 1\" solimp=\"0.95 0.99 0.001\"/>\n",
          name, vec(pos), quat(r), contype, num(params.table_friction), num(params.touch_distance),
          num(params.touch_distance), num(timeconst));
    };
    x += plane(kTableGeom, 2, 0.0);
    x += plane(kGripperTableGeom, 1, params.penetration_tolerance);
  }
  // The object: a free body at the origin of the map's object frame.
  const MassProperties& mp = object.mass;
  x += fmt::format("    <body name=\"{}\">\n      <freejoint name=\"{}\"/>\n", kObjectBody, kObjectBody);
  x +=
      fmt::format("      <inertial pos=\"{}\" mass=\"{}\" fullinertia=\"{} {} {} {} {} {}\"/>\n", vec(mp.com),
                  num(mp.mass), num(mp.inertia(0, 0)), num(mp.inertia(1, 1)), num(mp.inertia(2, 2)),
                  num(mp.inertia(0, 1)), num(mp.inertia(0, 2)), num(mp.inertia(1, 2)));
  for (std::size_t h = 0; h < object.hulls.size(); ++h)
    x +=
        fmt::format("      <geom class=\"object\" name=\"hull_{}\" type=\"mesh\" mesh=\"hull_{}\"/>\n", h, h);
  for (std::size_t s = 0; s < object.sphere_centers.size(); ++s)
    x += fmt::format("      <geom class=\"object\" type=\"sphere\" size=\"{}\" pos=\"{}\"/>\n",
                     num(object.sphere_radius), vec(object.sphere_centers[s]));
  x += "    </body>\n";

  // The gripper: a free wrist body (pose prescribed every step) with the palm and one body per
  // finger on a slide joint along its closing direction.
  x += fmt::format("    <body name=\"{}\">\n      <freejoint name=\"{}\"/>\n", kWristBody, kWristBody);
  x += fmt::format("      <inertial pos=\"0 0 0\" mass=\"{}\" diaginertia=\"{} {} {}\"/>\n", num(kWristMass),
                   num(kWristInertia), num(kWristInertia), num(kWristInertia));
  x += box_geom("      ", "palm", Eigen::Isometry3d::Identity(), geometry.palm);
  // Drive: constant force finger_force against joint damping finger_force / close_speed, so a
  // free finger closes at close_speed and a stalled one squeezes with exactly finger_force.
  // MuJoCo integrates the damping implicitly but its constraint solver does not see it; the
  // armature (reflected drive inertia) keeps timestep x damping / inertia <= 0.5, below which the
  // pads do not chatter against the object.
  const double damping = params.finger_force / params.close_speed;
  const double armature = std::max(params.finger_inertia, 2 * params.timestep * damping);
  for (std::size_t i = 0; i < gripper.fingers.size(); ++i) {
    const Finger& f = gripper.fingers[i];
    const FingerGeometry& g = geometry.fingers[i];
    const double inertia =
        params.finger_mass *
        (f.pad_width * f.pad_width + f.pad_height * f.pad_height + f.pad_thickness * f.pad_thickness) / 18.0;
    x += fmt::format("      <body name=\"{}\">\n", finger_name(i));
    x += fmt::format(
        "        <joint name=\"{}\" type=\"slide\" axis=\"{}\" range=\"0 {}\" damping=\"{}\" "
        "armature=\"{}\"/>\n",
        finger_name(i), vec(f.closing.normalized()), num(f.travel), num(damping), num(armature));
    x += fmt::format("        <inertial pos=\"{}\" mass=\"{}\" diaginertia=\"{} {} {}\"/>\n",
                     vec(g.to_wrist(g.pad.center())), num(params.finger_mass), num(inertia), num(inertia),
                     num(inertia));
    x += box_geom("        ", pad_name(i), g.wrist_from_local, g.pad);
    if (g.link.hi.z() > g.link.lo.z()) x += box_geom("        ", link_name(i), g.wrist_from_local, g.link);
    x += "      </body>\n";
  }
  x += "    </body>\n";
  x += "  </worldbody>\n";

  if (symmetric)
    x += fmt::format(
        "  <equality>\n    <joint joint1=\"{}\" joint2=\"{}\" polycoef=\"0 1 0 0 0\" solref=\"{} 1\"/>\n  "
        "</equality>\n",
        finger_name(1), finger_name(0), num(timeconst));
  x += "  <actuator>\n";
  for (std::size_t i = 0; i < gripper.fingers.size(); ++i)
    x += fmt::format("    <motor name=\"{}\" joint=\"{}\" gear=\"1\" ctrlrange=\"0 {}\"/>\n", finger_name(i),
                     finger_name(i), num(params.finger_force));
  x += "  </actuator>\n";
  x += "</mujoco>\n";
  return x;
}

}  // namespace graspmap::physics
