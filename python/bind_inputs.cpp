// Inputs: clouds and meshes (numpy in and out), file readers, preprocessing, the object model,
// grippers and the shipped gripper files.
#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "common.hpp"
#include "graspmap/cloud.hpp"
#include "graspmap/cloud_io.hpp"
#include "graspmap/error.hpp"
#include "graspmap/file_hash.hpp"
#include "graspmap/grade_weights_io.hpp"
#include "graspmap/gripper.hpp"
#include "graspmap/gripper_io.hpp"
#include "graspmap/object_input.hpp"
#include "graspmap/object_model.hpp"
#include "graspmap/preprocess.hpp"

#ifndef GRASPMAP_PYTHON_BUILD_GRIPPERS
#define GRASPMAP_PYTHON_BUILD_GRIPPERS "../share/graspmap/grippers"
#endif
#ifndef GRASPMAP_PYTHON_INSTALLED_GRIPPERS
#define GRASPMAP_PYTHON_INSTALLED_GRIPPERS "../../../share/graspmap/grippers"
#endif

namespace graspmap::python {

namespace fs = std::filesystem;

namespace {

using Release = py::call_guard<py::gil_scoped_release>;

// ---- shipped grippers

/// The folder holding this module's shared object.
fs::path module_dir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&module_dir), &info) == 0 || !info.dli_fname) return {};
  std::error_code ec;
  fs::path file = fs::weakly_canonical(fs::path(info.dli_fname), ec);
  if (ec) file = info.dli_fname;
  return file.parent_path();
}

}  // namespace

/// GRASPMAP_GRIPPER_DIR, else the first of the module-relative folders that exists: the build
/// tree's (build/python -> build/share/graspmap/grippers) and the installed layout's.
std::optional<std::string> gripper_dir() {
  if (const char* env = std::getenv("GRASPMAP_GRIPPER_DIR"); env && *env) return std::string(env);
  const fs::path here = module_dir();
  if (here.empty()) return std::nullopt;
  for (const char* rel : {GRASPMAP_PYTHON_BUILD_GRIPPERS, GRASPMAP_PYTHON_INSTALLED_GRIPPERS}) {
    std::error_code ec;
    if (fs::is_directory(here / rel, ec)) {
      const fs::path dir = fs::weakly_canonical(here / rel, ec);
      return (ec ? here / rel : dir).string();
    }
  }
  return std::nullopt;
}

namespace {

py::dict shipped_grippers() {
  py::dict out;
  const auto dir = gripper_dir();
  std::error_code ec;
  if (!dir || !fs::is_directory(*dir, ec)) return out;
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(*dir, ec))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) out[py::str(f.stem().string())] = f.string();
  return out;
}

std::string resolve_gripper(const std::string& name_or_path) {
  std::error_code ec;
  if (fs::exists(name_or_path, ec)) return name_or_path;
  const bool bare_name =
      name_or_path.find('/') == std::string::npos && fs::path(name_or_path).extension() != ".yaml";
  if (!bare_name) return name_or_path;  // load_gripper names the missing file
  const py::dict shipped = shipped_grippers();
  if (shipped.contains(name_or_path)) return shipped[py::str(name_or_path)].cast<std::string>();
  std::string list;
  for (const auto& item : shipped) list += (list.empty() ? "" : ", ") + item.first.cast<std::string>();
  throw Error("gripper '" + name_or_path + "' is neither a file nor a shipped gripper (" +
              (list.empty() ? std::string("none found: set GRASPMAP_GRIPPER_DIR") : list) + ")");
}

// ---- clouds

/// A cloud from numpy data, taken as the file readers take a file (graspmap::make_cloud): rows whose
/// point is not finite are dropped and normals are scaled to unit length, kept only when every
/// kept point has a finite non-zero one. So a cloud built from the values of a file is
/// bit-identical to the one read from it, and its map to `graspmap compute`'s.
Cloud cloud_from_arrays(const std::optional<DoubleArray>& points, const std::optional<DoubleArray>& normals,
                        const std::optional<Eigen::Vector3d>& viewpoint, const std::string& source,
                        bool from_mesh) {
  std::vector<Eigen::Vector3d> p, n;
  if (points) p = array_to_vectors(*points, "Cloud.points");
  if (normals) {
    n = array_to_vectors(*normals, "Cloud.normals");
    if (!n.empty() && n.size() != p.size())
      throw py::value_error("Cloud.normals: " + std::to_string(n.size()) + " normals for " +
                            std::to_string(p.size()) + " points");
  }
  Cloud c;
  if (!p.empty()) c = graspmap::make_cloud(std::move(p), std::move(n), source.empty() ? "points" : source);
  c.viewpoint = viewpoint;
  c.source = source;
  c.from_mesh = from_mesh;
  return c;
}

std::string cloud_repr(const Cloud& c) {
  std::string text = "Cloud(" + std::to_string(c.points.size()) + " points, " +
                     (c.normals.empty() ? "no normals" : "normals");
  if (c.viewpoint) text += ", viewpoint";
  if (c.from_mesh) text += ", from mesh";
  if (!c.source.empty()) text += ", source=" + py::repr(py::str(c.source)).cast<std::string>();
  return text + ")";
}

py::array_t<std::int64_t> faces_to_array(const std::vector<Eigen::Vector3i>& faces) {
  py::array_t<std::int64_t> out({py::ssize_t(faces.size()), py::ssize_t(3)});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < faces.size(); ++i)
    for (int j = 0; j < 3; ++j) a(py::ssize_t(i), j) = faces[i][j];
  return out;
}

std::vector<Eigen::Vector3i> array_to_faces(
    const py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>& a) {
  std::vector<Eigen::Vector3i> faces;
  if (a.size() == 0) return faces;
  if (a.ndim() != 2 || a.shape(1) != 3) throw py::value_error("Mesh.faces: expected an (M, 3) integer array");
  auto r = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) faces.emplace_back(int(r(i, 0)), int(r(i, 1)), int(r(i, 2)));
  return faces;
}

ObjectModel prepare_from_cloud(const Cloud& cloud, const ObjectInputParams& params) {
  Cloud copy = cloud;                  // copied under the GIL, prepared without it
  const ObjectInputParams p = params;  // NOLINT(performance-unnecessary-copy-initialization): under the GIL
  py::gil_scoped_release release;
  return prepare_object(std::move(copy), p);  // warnings: ObjectModel.warnings
}

}  // namespace

void bind_inputs(py::module_& m) {
  // ---- Cloud and Mesh
  py::class_<Cloud>(
      m, "Cloud",
      "A point cloud in the input frame (metres): points and optional outward unit normals as\n"
      "(N, 3) float64 arrays, an optional sensor viewpoint. The arrays are copies: assign a whole\n"
      "array to change them (cloud.points = P; assigned as they are).")
      .def(py::init(&cloud_from_arrays), py::arg("points") = py::none(), py::arg("normals") = py::none(),
           py::arg("viewpoint") = py::none(), py::arg("source") = "", py::arg("from_mesh") = false,
           "Cloud(points, normals=None, viewpoint=None, source='', from_mesh=False); points and normals\n"
           "(N, 3). The data are taken as the file readers take a file: rows with a non-finite point\n"
           "are dropped, normals are scaled to unit length and kept only if all are finite and\n"
           "non-zero. So the cloud (and its map) is bit-identical to reading a file with these values.")
      .def_property(
          "points", [](const Cloud& c) { return vectors_to_array(c.points); },
          [](Cloud& c, const DoubleArray& a) { c.points = array_to_vectors(a, "Cloud.points"); },
          "(N, 3) float64 points (m), input frame (a copy)")
      .def_property(
          "normals", [](const Cloud& c) { return vectors_to_array(c.normals); },
          [](Cloud& c, const std::optional<DoubleArray>& a) {
            c.normals = a ? array_to_vectors(*a, "Cloud.normals") : std::vector<Eigen::Vector3d>{};
          },
          "(N, 3) float64 outward unit normals, or an empty (0, 3) array when there are none (a copy)")
      .def_property(
          "viewpoint", [](const Cloud& c) { return c.viewpoint; },
          [](Cloud& c, const std::optional<Eigen::Vector3d>& v) { c.viewpoint = v; },
          "sensor origin (input frame) as a float64 (3,) copy, or None")
      .def_readwrite("from_mesh", &Cloud::from_mesh, "sampled from a closed mesh (a full model)")
      .def_readwrite("source", &Cloud::source, "file name, for messages")
      .def("__len__", [](const Cloud& c) { return c.points.size(); })
      .def("__repr__", &cloud_repr)
      .def("__copy__", [](const Cloud& c) { return c; })
      .def(
          "__deepcopy__", [](const Cloud& c, const py::dict&) { return c; }, py::arg("memo"));

  py::class_<Mesh>(m, "Mesh",
                   "A triangle mesh (input frame, metres): vertices (N, 3) float64, faces (M, 3) int64.")
      .def(py::init([](const DoubleArray& v,
                       const py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>& f) {
             Mesh mesh;
             mesh.vertices = array_to_vectors(v, "Mesh.vertices");
             mesh.faces = array_to_faces(f);
             return mesh;
           }),
           py::arg("vertices"), py::arg("faces"))
      .def_property(
          "vertices", [](const Mesh& mesh) { return vectors_to_array(mesh.vertices); },
          [](Mesh& mesh, const DoubleArray& a) { mesh.vertices = array_to_vectors(a, "Mesh.vertices"); },
          "(N, 3) float64 vertices (a copy)")
      .def_property(
          "faces", [](const Mesh& mesh) { return faces_to_array(mesh.faces); },
          [](Mesh& mesh, const py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>& a) {
            mesh.faces = array_to_faces(a);
          },
          "(M, 3) int64 vertex indices (a copy)")
      .def("__repr__", [](const Mesh& mesh) {
        return "Mesh(" + std::to_string(mesh.vertices.size()) + " vertices, " +
               std::to_string(mesh.faces.size()) + " faces)";
      });

  // ---- files
  m.def(
      "read_cloud", [](const std::string& path) { return read_cloud(path); }, py::arg("path"), Release(),
      "Reads a point cloud file (.pcd, .ply, .xyz, .txt, .pts) into a Cloud; non-finite points are\n"
      "dropped. Raises graspmap.Error naming the file and the problem.");
  m.def(
      "read_mesh", [](const std::string& path) { return read_mesh(path); }, py::arg("path"), Release(),
      "Reads a mesh (.obj, .stl, .off, .ply with faces). Raises graspmap.Error.");
  m.def("is_mesh_file", &is_mesh_file, py::arg("path"),
        "True for a mesh format (.obj, .stl, .off, or a .ply with faces).");
  m.def(
      "read_object_file",
      [](const std::string& path, const SamplingParams& sampling) {
        return read_object_file(path, sampling);
      },
      py::arg("path"), py::arg_v("sampling", SamplingParams{}, "SamplingParams()"), Release(),
      "Reads either kind of file: meshes are sampled with `sampling` (SamplingParams), clouds are\n"
      "read as they are. Raises graspmap.Error.");
  m.def("sample_mesh", &sample_mesh, py::arg("mesh"),
        py::arg_v("params", SamplingParams{}, "SamplingParams()"), py::arg("source") = "", Release(),
        "Samples points evenly over the mesh surface, with outward normals from the faces; `source`\n"
        "names the cloud in messages. Deterministic for params.seed.");
  m.def(
      "write_pcd",
      [](const Cloud& cloud, const std::string& path, bool binary, bool normals) {
        PcdWriteOptions options;
        options.binary = binary;
        options.normals = normals;
        write_pcd(cloud, path, options);
      },
      py::arg("cloud"), py::arg("path"), py::arg("binary") = true, py::arg("normals") = true,
      "Writes an unorganised PCD file (float32 fields; normals when the cloud has them and\n"
      "`normals`), atomically. Raises graspmap.Error.");
  m.def("file_hash", &file_fnv1a64, py::arg("path"),
        "FNV-1a 64-bit hash of the file's bytes as 16 hex digits: what maps store as input_hash.");
  m.def("load_grade_weights", &load_grade_weights, py::arg("path"),
        "Reads grade weights from YAML (config/grade-weights.yaml's format). Raises graspmap.Error.");

  // ---- preprocessing
  m.def("downsample", &downsample, py::arg("cloud"), py::arg("spacing"),
        "Voxel-grid downsampling: one point per occupied cube of side `spacing` (m); a new Cloud.");
  m.def(
      "estimate_normals", [](Cloud& cloud, const NormalParams& params) { estimate_normals(cloud, params); },
      py::arg("cloud"), py::arg_v("params", NormalParams{}, "NormalParams()"),
      "Estimates and orients unit normals IN PLACE (replaces cloud.normals): toward params.viewpoint\n"
      "or cloud.viewpoint when given, else outward. Raises graspmap.Error for < 3 points.");
  m.def(
      "segment_object",
      [](const Cloud& scene, const SegmentParams& params) {
        SupportPlane table;
        Cloud object = segment_object(scene, params, &table);
        return py::make_tuple(object, table);
      },
      py::arg("scene"), py::arg_v("params", SegmentParams{}, "SegmentParams()"),
      "Removes the dominant plane and returns (the chosen cluster as a new Cloud, the plane as a\n"
      "SupportPlane with its normal toward the cluster).");
  m.def("choose_support", &choose_support, py::arg("cloud"),
        py::arg_v("params", SupportParams{}, "SupportParams()"), py::arg("table") = py::none(),
        "The plane `cloud` rests on (input frame) under `params`, or None; `table` is a segmented\n"
        "scene's plane (Auto prefers it). Raises graspmap.Error for bad planes or an object below it.");

  // ---- the object model
  py::class_<ObjectModel, std::shared_ptr<ObjectModel>>(
      m, "ObjectModel",
      "The object in its object frame (origin at the centroid unless given): points, outward normals,\n"
      "the frame, radius, spacing, noise. Immutable; build it with prepare_object or load_object.")
      .def(
          py::init([](const Cloud& cloud, const ObjectParams& params) { return ObjectModel(cloud, params); }),
          py::arg("cloud"), py::arg_v("params", ObjectParams{}, "ObjectParams()"),
          "Builds the model from a cloud WITH normals (see estimate_normals / prepare_object).")
      .def_property_readonly(
          "points", [](const ObjectModel& o) { return vectors_to_array(o.points()); },
          "(N, 3) float64 points, object frame (a copy)")
      .def_property_readonly(
          "normals", [](const ObjectModel& o) { return vectors_to_array(o.normals()); },
          "(N, 3) float64 outward unit normals, object frame (a copy)")
      .def_property_readonly(
          "input_from_object", [](const ObjectModel& o) { return isometry_to_array(o.input_from_object()); },
          "4x4 pose of the object frame in the input frame: p_input = T @ [p_object, 1]")
      .def_property_readonly("radius", &ObjectModel::radius,
                             "largest distance of a point from the origin (m): rho")
      .def_property_readonly("spacing", &ObjectModel::spacing, "median nearest-neighbour distance (m)")
      .def_property_readonly("noise", &ObjectModel::noise, "surface noise estimate (m)")
      .def_property_readonly(
          "bounds",
          [](const ObjectModel& o) {
            const Eigen::AlignedBox3d b = o.bounds();
            return py::make_tuple(Eigen::Vector3d(b.min()), Eigen::Vector3d(b.max()));
          },
          "(min, max) corners of the points' bounding box, object frame")
      .def_property_readonly(
          "viewpoint", [](const ObjectModel& o) { return o.viewpoint(); },
          "sensor viewpoint in the object frame (single views), or None")
      .def_property_readonly(
          "support", [](const ObjectModel& o) { return o.support(); },
          "SupportPlane the object rests on, object frame, or None")
      .def_property_readonly("warnings", &ObjectModel::warnings,
                             "list of str: what the checks noticed without refusing the cloud (a flat cloud, "
                             "a viewpoint inside the points' hull)")
      .def_property_readonly("viewpoint_ignored", &ObjectModel::viewpoint_ignored,
                             "True when the cloud's viewpoint lay inside its hull and was dropped")
      .def(
          "nearest",
          [](const ObjectModel& o, const DoubleArray& q, int k) {
            std::vector<int> ids;
            std::vector<double> d2;
            o.nearest(to_vector3(q, "nearest"), k, ids, d2);
            return py::make_tuple(py::array_t<int>(py::ssize_t(ids.size()), ids.data()),
                                  py::array_t<double>(py::ssize_t(d2.size()), d2.data()));
          },
          py::arg("point"), py::arg("k"),
          "The k nearest points to `point` (object frame): (indices, squared distances), nearest first.")
      .def("__len__", &ObjectModel::size)
      .def("__repr__", [](const ObjectModel& o) {
        return "ObjectModel(" + std::to_string(o.size()) + " points, radius " + std::to_string(o.radius()) +
               " m" + (o.viewpoint() ? ", single view" : "") + ")";
      });

  m.def("prepare_object", &prepare_from_cloud, py::arg("cloud"),
        py::arg_v("params", ObjectInputParams{}, "ObjectInputParams()"),
        "Cloud -> ObjectModel, in this order: viewpoint override, segmentation, downsampling, normals\n"
        "(estimated when missing or params.recompute_normals), ObjectModel. Raises graspmap.Error.");
  m.def(
      "prepare_object",
      [](const DoubleArray& points, const std::optional<DoubleArray>& normals,
         const std::optional<Eigen::Vector3d>& viewpoint, const ObjectInputParams& params,
         const std::string& source) {
        return prepare_from_cloud(cloud_from_arrays(points, normals, viewpoint, source, false), params);
      },
      py::arg("points"), py::arg("normals") = py::none(), py::kw_only(), py::arg("viewpoint") = py::none(),
      py::arg_v("params", ObjectInputParams{}, "ObjectInputParams()"), py::arg("source") = "",
      "The same from numpy: points (N, 3) in metres, optional outward normals (N, 3) (estimated\n"
      "when None), optional sensor viewpoint (3,) for a single view; the data are taken as\n"
      "Cloud(points, normals, viewpoint) takes them (non-finite rows dropped, normals unit).");
  m.def(
      "load_object",
      [](const std::string& path, const ObjectInputParams& params) { return load_object(path, params); },
      py::arg("path"), py::arg_v("params", ObjectInputParams{}, "ObjectInputParams()"), Release(),
      "Reads (read_object_file with params.sampling) and prepares (prepare_object) an object file:\n"
      "what `graspmap compute` does with its input. Raises graspmap.Error naming the file.");

  // ---- grippers
  py::class_<Box>(m, "Box", "An axis-aligned box in a local frame: centre and full side lengths (m).")
      .def_property_readonly("center", [](const Box& b) { return Eigen::Vector3d(b.center); })
      .def_property_readonly("size", [](const Box& b) { return Eigen::Vector3d(b.size); })
      .def("__repr__", [](const Box& b) {
        return "Box(center=" + py::repr(py::cast(Eigen::Vector3d(b.center))).cast<std::string>() +
               ", size=" + py::repr(py::cast(Eigen::Vector3d(b.size))).cast<std::string>() + ")";
      });
  py::class_<Finger>(m, "Finger", "One finger in the wrist frame, open position (docs/gripper.md).")
      .def_property_readonly(
          "pad_center", [](const Finger& f) { return Eigen::Vector3d(f.pad_center); },
          "centre of the pad's contact face (wrist frame, m)")
      .def_property_readonly(
          "closing", [](const Finger& f) { return Eigen::Vector3d(f.closing); }, "unit closing direction")
      .def_readonly("travel", &Finger::travel, "how far the pad can move along `closing` (m)")
      .def_readonly("pad_width", &Finger::pad_width)
      .def_readonly("pad_height", &Finger::pad_height)
      .def_readonly("pad_thickness", &Finger::pad_thickness)
      .def_readonly("length", &Finger::length)
      .def_readonly("link_width", &Finger::link_width);
  py::class_<GripperModel>(
      m, "GripperModel",
      "A validated gripper (docs/gripper.md), read-only; load_gripper / parse_gripper build it.\n"
      "Wrist frame: origin at the palm centre, z = approach, x = closing direction of finger 1.")
      .def_readonly("name", &GripperModel::name)
      .def_readonly("kind", &GripperModel::kind, "'parallel', 'radial' or 'custom'")
      .def_readonly("closing", &GripperModel::closing, "Closing.Symmetric or Closing.Independent")
      .def_readonly("fingers", &GripperModel::fingers, "list of Finger")
      .def_readonly("palm", &GripperModel::palm, "palm Box in the wrist frame (z <= 0)")
      .def_readonly("tcp_offset", &GripperModel::tcp_offset, "tool centre point along +z (m)")
      .def_readonly("force", &GripperModel::force, "grip force of each pad from the data sheet (N), or None")
      .def_readonly("close_speed", &GripperModel::close_speed,
                    "free closing speed of each finger from the data sheet (m/s), or None")
      .def_readonly("yaml_text", &GripperModel::yaml_text, "the file's text, stored in maps")
      .def("reach", &GripperModel::reach,
           "Largest distance from the wrist origin to the palm or an open finger's swept volume (m).")
      .def("__repr__",
           [](const GripperModel& g) {
             return "GripperModel(name=" + py::repr(py::str(g.name)).cast<std::string>() +
                    ", kind=" + py::repr(py::str(g.kind)).cast<std::string>() +
                    ", fingers=" + std::to_string(g.fingers.size()) + ")";
           })
      .def("__copy__", [](const GripperModel& g) { return g; })
      .def(
          "__deepcopy__", [](const GripperModel& g, const py::dict&) { return g; }, py::arg("memo"));
  m.def(
      "load_gripper", [](const std::string& path) { return load_gripper(resolve_gripper(path)); },
      py::arg("path"),
      "Reads and validates a gripper YAML file. A bare name without '/' or '.yaml' that is not a\n"
      "file names a shipped gripper ('robotiq-2f85', 'franka-hand', 'radial-3f'; see\n"
      "shipped_grippers()). Raises graspmap.Error naming the file and the field.");
  m.def("parse_gripper", &parse_gripper, py::arg("text"), py::arg("source") = "<string>",
        "Parses and validates gripper YAML text; `source` names it in messages. Raises graspmap.Error.");
  m.def("gripper_dir", &gripper_dir,
        "The folder of the shipped gripper files, or None: $GRASPMAP_GRIPPER_DIR when set, else the\n"
        "one found relative to this module (build/share/graspmap/grippers for build/python,\n"
        "PREFIX/share/graspmap/grippers for an installed module).");
  m.def("shipped_grippers", &shipped_grippers,
        "{name: path} of the shipped gripper files in gripper_dir(), sorted by name ({} when none).");
}

}  // namespace graspmap::python
