// Simulation from Python (docs/python.md, "Simulation"): the depth camera of `graspmap scan`
// (sensor.hpp) and MuJoCo trials of arbitrary wrist poses (physics.hpp), numpy in and out.
// Scans and trials run without the GIL.
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "common.hpp"
#include "graspmap/error.hpp"
#include "graspmap/physics.hpp"
#include "graspmap/sensor.hpp"

namespace graspmap::python {

namespace {

/// PhysicsParams from {field: value} (physics_param_fields names); unknown keys raise KeyError.
PhysicsParams physics_params(const py::dict& values) {
  PhysicsParams p;
  for (const auto& [key, value] : values) {
    const std::string name = py::str(key);
    bool found = false;
    for (const auto& f : physics_param_fields()) {
      if (name != f.name) continue;
      const double v = value.cast<double>();
      std::visit(
          [&](auto member) {
            using T = std::remove_reference_t<decltype(p.*member)>;
            if constexpr (std::is_same_v<T, int>) {
              if (v != std::floor(v))
                throw py::value_error("PhysicsParams::" + name + ": must be an integer");
            }
            p.*member = T(v);
          },
          f.member);
      found = true;
    }
    if (!found) throw py::key_error("PhysicsParams has no field '" + name + "'");
  }
  check(p);
  return p;
}

py::dict physics_dict(const PhysicsParams& p) {
  py::dict d;
  for (const auto& f : physics_param_fields()) d[f.name] = f.get(p);
  return d;
}

py::dict py_scan(const Mesh& mesh, const DoubleArray& world_from_camera, bool noise, std::uint64_t seed) {
  const Eigen::Isometry3d pose = to_isometry(world_from_camera, "world_from_camera");
  ScanOptions options;
  options.noise.enabled = noise;
  options.noise.seed = seed;
  View view;
  view.world_from_camera = pose;
  DepthScan scan;
  Cloud finite;
  {
    py::gil_scoped_release release;
    scan = scan_mesh(mesh, view, options);
    finite = finite_cloud(scan);
  }
  py::dict out;
  out["points"] = vectors_to_array(finite.points);
  out["normals"] = vectors_to_array(finite.normals);
  out["viewpoint"] = Eigen::Vector3d(scan.view.origin());
  out["width"] = scan.width;
  out["height"] = scan.height;
  out["pixels_with_return"] = scan.valid_count();
  return out;
}

/// A PhysicsTrial with one workspace, shared by the calls on it under a lock (as CellEvaluator).
class Trials {
 public:
  Trials(const ObjectGeometry& object, const GripperModel& gripper, const PhysicsParams& params,
         const std::optional<SupportPlane>& table)
      : trial_(object, gripper, params, table) {}

  TrialResult run(const DoubleArray& pose) {
    const Eigen::Isometry3d t = to_isometry(pose, "frame_from_wrist");
    py::gil_scoped_release release;
    const std::lock_guard<std::mutex> lock(mutex_);
    return trial_.run(t, workspace_);
  }
  const PhysicsTrial& trial() const { return trial_; }

 private:
  PhysicsTrial trial_;
  TrialWorkspace workspace_;
  std::mutex mutex_;
};

}  // namespace

void bind_simulation(py::module_& m) {
  m.def(
      "look_at",
      [](const DoubleArray& eye, const DoubleArray& target, const DoubleArray& up) {
        return isometry_to_array(
            look_at(to_vector3(eye, "eye"), to_vector3(target, "target"), to_vector3(up, "up"))
                .world_from_camera);
      },
      py::arg("eye"), py::arg("target"), py::arg("up") = Eigen::Vector3d(Eigen::Vector3d::UnitZ()),
      "world_from_camera (4x4, optical frame: z forward, y down) of a camera at eye looking at target.");
  m.def("scan_mesh", &py_scan, py::arg("mesh"), py::arg("world_from_camera"), py::arg("noise") = true,
        py::arg("seed") = 1,
        "One simulated depth view of the mesh (docs/sensor.md: the default 640x480 camera and, with\n"
        "noise, the default structured-light noise of that seed). Returns a dict: points and normals\n"
        "(N, 3) of the pixels with a return, in the mesh's frame; viewpoint (the camera origin), width,\n"
        "height, pixels_with_return. Without the GIL.");

  py::class_<ObjectGeometry>(m, "ObjectGeometry", "An object's collision geometry for physics trials.")
      .def_property_readonly(
          "hulls",
          [](const ObjectGeometry& g) {
            py::list out;
            for (const auto& h : g.hulls) out.append(vectors_to_array(h));
            return out;
          },
          "convex pieces: a list of (N, 3) vertex arrays")
      .def_readonly("source", &ObjectGeometry::source);
  m.def(
      "load_collision_hulls",
      [](const std::string& dir, const DoubleArray& object_from_input) {
        return load_collision_hulls(dir, to_isometry(object_from_input, "object_from_input"));
      },
      py::arg("dir"), py::arg("object_from_input"),
      "Every *.obj / *.stl of dir as one convex piece, moved by object_from_input (4x4).");
  m.def(
      "convex_hull_of_mesh",
      [](const std::string& file, const DoubleArray& object_from_input) {
        return convex_hull_of_mesh(file, to_isometry(object_from_input, "object_from_input"));
      },
      py::arg("mesh_file"), py::arg("object_from_input"),
      "One convex piece: the hull of the mesh file's vertices, moved by object_from_input (4x4).");

  py::class_<TrialResult>(m, "TrialResult", "The outcome of one MuJoCo grasp trial (docs/validation.md).")
      .def_property_readonly(
          "outcome", [](const TrialResult& r) { return std::string(to_string(r.outcome)); },
          "'success', 'infeasible', 'no_grasp', 'dropped_lift', 'dropped_hold', "
          "'dropped_shake', 'slipped' or 'table_collision'")
      .def_property_readonly("success", &TrialResult::success)
      .def_property_readonly("feasible", &TrialResult::feasible)
      .def_readonly("slip", &TrialResult::slip, "m")
      .def_readonly("pads_in_contact", &TrialResult::pads_in_contact)
      .def_readonly("sim_time", &TrialResult::sim_time, "s")
      .def_readonly("detail", &TrialResult::detail);

  py::class_<Trials>(
      m, "PhysicsTrial",
      "MuJoCo trials of any wrist pose on an object's collision geometry (docs/validation.md).\n"
      "The frame of the geometry, the table and the poses is one frame; with a table the\n"
      "object settles on it first. run() is deterministic: a pose's result does not depend\n"
      "on what ran before.")
      .def(py::init([](const ObjectGeometry& object, const GripperModel& gripper, const py::dict& params,
                       const std::optional<SupportPlane>& table) {
             return std::make_unique<Trials>(object, gripper, physics_params(params), table);
           }),
           py::arg("object"), py::arg("gripper"), py::arg("params") = py::dict(),
           py::arg("table") = py::none(),
           "params: {PhysicsParams field: value} (docs/validation.md); table: a SupportPlane or None.")
      .def("run", &Trials::run, py::arg("frame_from_wrist"),
           "One trial with the open gripper's wrist at frame_from_wrist (4x4). Without the GIL.")
      .def_property_readonly(
          "params", [](const Trials& t) { return physics_dict(t.trial().params()); },
          "the parameters as used (drive resolved), as a dict")
      .def_property_readonly(
          "settled_pose", [](const Trials& t) { return isometry_to_array(t.trial().settled_pose()); },
          "the object's pose after settling on the table (identity without one)");
}

}  // namespace graspmap::python
