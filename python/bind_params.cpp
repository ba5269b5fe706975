// Enums, parameter structs (with the C++ defaults), the grid, grade weights and measure names.
#include <string>

#include "common.hpp"
#include "graspmap/cloud.hpp"
#include "graspmap/grasp.hpp"
#include "graspmap/grid.hpp"
#include "graspmap/map.hpp"
#include "graspmap/map_builder.hpp"
#include "graspmap/map_io.hpp"
#include "graspmap/measures.hpp"
#include "graspmap/object_model.hpp"
#include "graspmap/observation.hpp"
#include "graspmap/planner.hpp"
#include "graspmap/preprocess.hpp"
#include "graspmap/so3_grid.hpp"

namespace graspmap::python {

namespace {

/// Binds a plain struct's attributes and records their names for __repr__.
template <class T>
class StructBinder {
 public:
  StructBinder(py::module_& m, const char* name, const char* doc) : cls_(m, name, doc) {}

  /// A scalar or nested-struct attribute (nested structs are returned by reference, so
  /// `params.simulation.compliance = 0.003` changes `params`).
  template <class D>
  StructBinder& field(const char* name, D T::*member, const char* doc) {
    cls_.def_readwrite(name, member, doc);
    names_.emplace_back(name);
    return *this;
  }
  /// An attribute returned as a copy (numpy vectors and matrices, optionals): assign the whole
  /// value to change it.
  template <class D>
  StructBinder& value(const char* name, D T::*member, const char* doc) {
    cls_.def_property(
        name, [member](const T& self) { return D(self.*member); },
        [member](T& self, const D& v) { self.*member = v; }, doc);
    names_.emplace_back(name);
    return *this;
  }
  py::class_<T>& cls() { return cls_; }
  py::class_<T>& finish() {
    add_struct_protocol(cls_, names_);
    return cls_;
  }

 private:
  py::class_<T> cls_;
  std::vector<std::string> names_;
};

}  // namespace

int measure_index(const std::string& name) {
  const auto& names = measure_names();
  for (int i = 0; i < kMeasureCount; ++i)
    if (names[std::size_t(i)] == name) return i;
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + std::string(n);
  throw py::key_error("unknown measure '" + name + "' (one of " + list + ")");
}

py::array_t<double> measures_array(const MeasureValues& v) {
  py::array_t<double> out(kMeasureCount);
  auto a = out.mutable_unchecked<1>();
  for (int i = 0; i < kMeasureCount; ++i) a(i) = v[std::size_t(i)];
  return out;
}

namespace {

MeasureValues to_measures(const DoubleArray& a, const char* what) {
  if (a.ndim() != 1 || a.shape(0) != kMeasureCount)
    throw py::value_error(std::string(what) + ": expected " + std::to_string(kMeasureCount) +
                          " values, one per measure (measure_names())");
  MeasureValues v{};
  for (int i = 0; i < kMeasureCount; ++i) v[std::size_t(i)] = a.at(i);
  return v;
}

}  // namespace

void bind_params(py::module_& m) {
  // ---- enums
  py::enum_<ScanMethod>(m, "ScanMethod", "Which cells a map evaluates (C++ graspmap::ScanMethod).")
      .value("Surface", ScanMethod::Surface,
             "only cells reached by putting a finger pad on the surface (default)")
      .value("Volume", ScanMethod::Volume, "every cell of the grid: the exhaustive baseline")
      .def_property_readonly(
          "file_name", [](ScanMethod s) { return std::string(to_string(s)); },
          "the name in map files and the CLI: 'surface' or 'volume'");
  py::enum_<Observation>(m, "Observation",
                         "How much of the object the map's cloud showed (docs/observation.md).")
      .value("Unknown", Observation::Unknown, "read from a map written before the flags existed")
      .value("Complete", Observation::Complete,
             "no viewpoint: the cloud is the whole object, flags not computed")
      .value("SingleView", Observation::SingleView,
             "a viewpoint was known and the unobserved flags were computed")
      .value("NotComputed", Observation::NotComputed, "a viewpoint, but the flags were switched off")
      .def_property_readonly(
          "file_name", [](Observation o) { return std::string(to_string(o)); },
          "the name in map files: 'single_view', 'complete', 'not_computed', '' for Unknown");
  py::enum_<FrameMode>(m, "FrameMode", "Axes of the object frame (docs/conventions.md).")
      .value("Input", FrameMode::Input, "the input file's axes (default)")
      .value("PCA", FrameMode::PCA, "the points' principal axes");
  py::enum_<SupportMode>(m, "SupportMode", "How the support plane is chosen (SupportParams.mode).")
      .value("Auto", SupportMode::Auto,
             "a segmented scene's table, else the lowest point along `up` (none for a camera-frame view)")
      .value("NoSupport", SupportMode::None, "no support: grasps from every side")
      .value("Height", SupportMode::Height, "the plane up . p = height (input frame)")
      .value("Plane", SupportMode::Plane, "the plane a x + b y + c z + d = 0 (input frame)");
  py::enum_<Closing>(m, "Closing", "How a gripper's fingers close.")
      .value("Symmetric", Closing::Symmetric,
             "jaws close together, centring on the object (parallel grippers)")
      .value("Independent", Closing::Independent, "each finger closes until it touches");
  py::enum_<PoseOutcome>(m, "PoseOutcome",
                         "What became of an evaluated wrist pose, in the order the tests are applied.")
      .value("Collision", PoseOutcome::Collision,
             "the open gripper (with the collision margin) holds object points")
      .value("TooFewContacts", PoseOutcome::TooFewContacts,
             "fewer than two fingers touch the object when closing")
      .value("Rejected", PoseOutcome::Rejected,
             "a grasp, but the acceptance tests (AcceptanceParams) turn it down")
      .value("Graspable", PoseOutcome::Graspable, "a grasp the map keeps");

  // ---- measures and grade weights
  m.attr("MEASURE_COUNT") = int(kMeasureCount);
  m.def(
      "measure_names",
      [] {
        std::vector<std::string> names;
        for (const auto& n : measure_names()) names.emplace_back(n);
        return names;
      },
      "The measure names in column order of GraspMap.measures and MapCell.measures (docs/measures.md).");
  m.def("measure_index", &measure_index, py::arg("name"),
        "Column of the measure named `name` (KeyError for an unknown name).");

  py::class_<GradeWeights>(
      m, "GradeWeights",
      "Grade weights: grade = sum_k w_k * normalised(measure_k) / sum_k w_k (docs/measures.md).\n"
      "GradeWeights() is all zeros; GradeWeights.defaults() the documented defaults.\n"
      "Index by measure name: w['alignment_min'] = 0.3.")
      .def(py::init<>())
      .def_static("defaults", &GradeWeights::defaults, "The documented default weights.")
      .def_property(
          "weights", [](const GradeWeights& w) { return measures_array(w.weights); },
          [](GradeWeights& w, const DoubleArray& a) { w.weights = to_measures(a, "GradeWeights.weights"); },
          "Weight per measure, in measure_names() order (a copy; the 'grade' entry is ignored).")
      .def("__getitem__", [](const GradeWeights& w,
                             const std::string& name) { return w.weights[std::size_t(measure_index(name))]; })
      .def("__setitem__", [](GradeWeights& w, const std::string& name,
                             double v) { w.weights[std::size_t(measure_index(name))] = v; })
      .def(
          "as_dict",
          [](const GradeWeights& w) {
            py::dict d;
            for (int i = 1; i < kMeasureCount; ++i)
              d[py::str(std::string(measure_names()[std::size_t(i)]))] = w.weights[std::size_t(i)];
            return d;
          },
          "{measure name: weight}, without 'grade'.")
      .def("__repr__",
           [](const GradeWeights& w) {
             std::string text = "GradeWeights(";
             bool first = true;
             for (int i = 1; i < kMeasureCount; ++i)
               if (w.weights[std::size_t(i)] != 0) {
                 text += (first ? "" : ", ") + std::string(measure_names()[std::size_t(i)]) + "=" +
                         py::repr(py::float_(w.weights[std::size_t(i)])).cast<std::string>();
                 first = false;
               }
             return text + ")";
           })
      .def("__copy__", [](const GradeWeights& w) { return w; })
      .def(
          "__deepcopy__", [](const GradeWeights& w, const py::dict&) { return w; }, py::arg("memo"));
  m.def(
      "combine_grade",
      [](const DoubleArray& values, const GradeWeights& weights) {
        return combine_grade(to_measures(values, "combine_grade"), weights);
      },
      py::arg("measures"), py::arg("weights"),
      "The grade of a row of measures (MEASURE_COUNT values) under `weights` (docs/measures.md).");

  // ---- grid
  auto grid = StructBinder<GridSpec>(
      m, "GridSpec",
      "The map's grid: voxels (x fastest) times the orientations of an SO(3) grid.\n"
      "cell_id = voxel_index * orientation_count + orientation (docs/conventions.md).");
  grid.value("origin", &GridSpec::origin, "centre of voxel (0,0,0), object frame (m), float64 (3,)")
      .field("resolution", &GridSpec::resolution, "voxel side (m)")
      .value("dims", &GridSpec::dims, "voxels along x, y, z, int (3,)")
      .field("orientation_count", &GridSpec::orientation_count, "orientations per voxel");
  grid.cls()
      .def("voxel_count", &GridSpec::voxel_count)
      .def("cell_count", &GridSpec::cell_count)
      .def(
          "voxel_index", [](const GridSpec& g, const Eigen::Vector3i& v) { return g.voxel_index(v); },
          py::arg("coords"), "Linear voxel index of integer voxel coordinates (x fastest).")
      .def("voxel_coords", &GridSpec::voxel_coords, py::arg("voxel_index"))
      .def("voxel_center", &GridSpec::voxel_center, py::arg("voxel_index"),
           "Centre of a voxel, object frame (m).")
      .def("cell_id", &GridSpec::cell_id, py::arg("voxel_index"), py::arg("orientation"))
      .def(
          "split_cell_id",
          [](const GridSpec& g, std::int64_t id) {
            return py::make_tuple(id / g.orientation_count, int(id % g.orientation_count));
          },
          py::arg("cell_id"), "(voxel_index, orientation) of a cell id.");
  grid.finish();
  m.def(
      "orientation_grid",
      [](int n) {
        const std::vector<Eigen::Quaterniond> q = orientation_grid(n);
        return quaternions_to_array(
            q.size(), [&](std::size_t i) -> const auto& { return q[i]; });
      },
      py::arg("n"),
      "The map's n orientations as an (n, 4) array of quaternions in (w, x, y, z) order; row i is\n"
      "orientation i of every voxel. Raises graspmap.Error for an invalid n (docs/so3-grid.md).");
  m.def("is_valid_orientation_count", &is_valid_orientation_count, py::arg("n"),
        "True for 72 * 8^l (Hopf grids) and the aligned sizes 88, 600, 4632, ...");

  // ---- object input
  StructBinder<SamplingParams>(m, "SamplingParams",
                               "How meshes are turned into clouds; spacing is used when > 0.")
      .field("point_count", &SamplingParams::point_count, "points sampled over the surface (default 5000)")
      .field("spacing", &SamplingParams::spacing,
             "if > 0: sample so that neighbours are about this far apart (m)")
      .field("seed", &SamplingParams::seed, "the sampler is deterministic for a seed")
      .finish();
  StructBinder<SegmentParams>(m, "SegmentParams",
                              "Scene segmentation: dominant plane (RANSAC), then Euclidean clusters.")
      .field("plane_distance", &SegmentParams::plane_distance,
             "RANSAC inlier distance of the dominant plane (m)")
      .field("plane_iterations", &SegmentParams::plane_iterations,
             "RANSAC iterations (seeded, deterministic)")
      .field("cluster_distance", &SegmentParams::cluster_distance,
             "Euclidean clustering neighbour distance (m)")
      .field("min_cluster_points", &SegmentParams::min_cluster_points, "smaller clusters are ignored")
      .value("pick", &SegmentParams::pick,
             "keep the cluster nearest this point (input frame); None: the largest")
      .field("seed", &SegmentParams::seed, "RANSAC seed")
      .finish();
  StructBinder<NormalParams>(m, "NormalParams", "Normal estimation by k-nearest-neighbour PCA.")
      .field("k", &NormalParams::k, "neighbours used in the PCA fit")
      .value("viewpoint", &NormalParams::viewpoint,
             "orient toward this point (single views); None: the cloud's viewpoint, else outward")
      .finish();
  StructBinder<SupportPlane>(m, "SupportPlane",
                             "A plane normal . p + offset = 0; the unit normal points from the support into\n"
                             "free space, the object lies where height(p) >= 0.")
      .value("normal", &SupportPlane::normal, "unit normal (3,), toward free space")
      .field("offset", &SupportPlane::offset, "m")
      .finish()
      .def(
          "height",
          [](const SupportPlane& s, const DoubleArray& p) { return s.height(to_vector3(p, "height")); },
          py::arg("point"), "Signed height of `point` above the plane (m).");
  StructBinder<SupportParams>(
      m, "SupportParams", "How the plane the object rests on is chosen (choose_support; compute --support).")
      .field("mode", &SupportParams::mode, "SupportMode (default Auto)")
      .value("up", &SupportParams::up, "the input frame's up direction (default +z)")
      .field("height", &SupportParams::height, "Height: the plane's height along up (m)")
      .value("plane", &SupportParams::plane, "Plane: (a, b, c, d), (a, b, c) toward free space")
      .finish();
  StructBinder<ObjectParams>(m, "ObjectParams", "How the object model and its frame are built.")
      .field("frame", &ObjectParams::frame,
             "FrameMode.Input (input axes, default) or FrameMode.PCA (principal axes)")
      .field("min_points", &ObjectParams::min_points, "fewer points than this is an error")
      .value("input_from_object", &ObjectParams::input_from_object,
             "a given object frame as a 4x4 rigid matrix (p_input = T @ p_object), e.g. another map's\n"
             "input_from_object; None: the centroid frame. `frame` is then ignored.")
      .value("support", &ObjectParams::support,
             "SupportPlane the object rests on (input frame), or None; the object frame's z is then its\n"
             "normal unless the frame is given")
      .finish();
  StructBinder<ObjectInputParams>(
      m, "ObjectInputParams",
      "The cloud -> object-model steps (prepare_object, load_object), applied in this order:\n"
      "viewpoint override, segmentation, downsampling, normals, support, ObjectModel.")
      .field("sampling", &ObjectInputParams::sampling, "SamplingParams, for meshes")
      .field("downsample", &ObjectInputParams::downsample, "voxel spacing (m); 0 = keep every point")
      .field("segment", &ObjectInputParams::segment, "remove the dominant plane, keep one cluster")
      .field("segmentation", &ObjectInputParams::segmentation, "SegmentParams")
      .value("viewpoint", &ObjectInputParams::viewpoint,
             "sensor position (input frame) overriding the cloud's; None: keep it")
      .field("recompute_normals", &ObjectInputParams::recompute_normals,
             "ignore the cloud's normals and estimate them")
      .field("normals", &ObjectInputParams::normals, "NormalParams")
      .field("support", &ObjectInputParams::support, "SupportParams (ignored when object.support is set)")
      .field("object", &ObjectInputParams::object, "ObjectParams")
      .finish();

  // ---- map building
  StructBinder<SimulationParams>(m, "SimulationParams",
                                 "Contact simulation of one wrist pose (docs/simulation.md).")
      .field("collision_margin", &SimulationParams::collision_margin,
             "the open gripper's boxes grown by this must hold no point (m); negative: points that deep are "
             "tolerated")
      .field("compliance", &SimulationParams::compliance, "pad compliance depth (m)")
      .field("noise_band", &SimulationParams::noise_band,
             "the patch band adds this many times the surface noise")
      .field("approach_clearance", &SimulationParams::approach_clearance,
             "the open gripper swept back along -approach by this must be free and clear the support (m)")
      .finish();
  StructBinder<MeasureParams>(m, "MeasureParams", "Quality measures (docs/measures.md).")
      .field("friction", &MeasureParams::friction, "mu, for the friction-cone test and the wrench measures")
      .field("cone_edges", &MeasureParams::cone_edges, "friction cone edges m")
      .field("max_contacts_per_patch", &MeasureParams::max_contacts_per_patch, "patch reduction bound")
      .field("wrench", &MeasureParams::wrench,
             "compute the classical wrench measures on the kept cells (a fraction of a ms per cell; NaN when "
             "off)")
      .field("volume", &MeasureParams::volume,
             "with wrench: also gws_volume_l1 (about 20 ms per cell; NaN when off)")
      .field("linf", &MeasureParams::linf, "with wrench: also epsilon_linf (costly; 0 when off)")
      .field("grip_force", &MeasureParams::grip_force,
             "normal force of each pad for friction_load (N; 0 = the gripper's force, else 20 N)")
      .field("object_mass", &MeasureParams::object_mass,
             "object mass for friction_load (kg; 0 = density x the points' hull volume)")
      .field("density", &MeasureParams::density, "kg/m^3, for object_mass 0")
      .field("torsional_friction", &MeasureParams::torsional_friction,
             "largest torsional friction coefficient of a pad (m; spin torque <= this x normal force)")
      .field("acceleration", &MeasureParams::acceleration,
             "friction_load also holds the object accelerated by this along any axis (m/s^2; 0 = static)")
      .field("angular_acceleration", &MeasureParams::angular_acceleration,
             "... and turned with this about any axis (rad/s^2; 0 = static)")
      .finish();
  StructBinder<SurfaceScanParams>(m, "SurfaceScanParams",
                                  "The surface scan's candidate generation (docs/map-builder.md).")
      .field("normal_cone", &SurfaceScanParams::normal_cone,
             "max angle between a finger's force and a point's inward normal (radians; default 75 degrees)")
      .field("sample_spacing", &SurfaceScanParams::sample_spacing,
             "surface sample spacing (m); 0 = 1.5 x resolution, at most half the smallest pad side")
      .field("margin_factor", &SurfaceScanParams::margin_factor, "sweeps grown by this many sample spacings")
      .finish();
  StructBinder<AcceptanceParams>(m, "AcceptanceParams",
                                 "Which simulated grasps a map keeps (docs/map-builder.md).")
      .field("min_support", &AcceptanceParams::min_support,
             "worst finger's support must reach this (0 = off)")
      .field("friction_cone", &AcceptanceParams::friction_cone, "the friction-cone test must pass")
      .field("max_centroid_distance", &AcceptanceParams::max_centroid_distance,
             "contacts' centroid within this many object radii of the object's (>= 1 = off)")
      .field("max_friction_load", &AcceptanceParams::max_friction_load,
             "pads need at most this share of their friction to hold the weight (inf = off)")
      .field("max_push", &AcceptanceParams::max_push,
             "coupled jaws push the object at most this far before both touch (m; >= 1 = off)")
      .field("single_view", &AcceptanceParams::single_view, "apply these tests to single-view clouds too")
      .finish();
  StructBinder<ObservationParams>(m, "ObservationParams",
                                  "Unobserved-space flags of single-view clouds (docs/observation.md).")
      .field("enabled", &ObservationParams::enabled, "compute the flags when the object has a viewpoint")
      .field("bin_factor", &ObservationParams::bin_factor, "bin side = this x the points' angular spacing")
      .field("dilation", &ObservationParams::dilation,
             "empty bins take the nearest range within this many bins")
      .field("tolerance", &ObservationParams::tolerance,
             "behind the surface by more than this is unobserved (m); 0 = 3 x spacing")
      .field("fov_margin", &ObservationParams::fov_margin,
             "observed extent margin (m); 0 = the gripper's reach")
      .field("face_points", &ObservationParams::face_points,
             "samples per side of a pad's contact face (>= 2)")
      .field("path_step", &ObservationParams::path_step,
             "sample step along a closing path (m); 0 = the point spacing")
      .finish();
  StructBinder<MapParams>(
      m, "MapParams",
      "Everything build_map needs besides the object and the gripper; the defaults are the CLI's.")
      .field("method", &MapParams::method, "ScanMethod.Surface (default) or ScanMethod.Volume")
      .field("resolution", &MapParams::resolution, "voxel side (m)")
      .field("orientations", &MapParams::orientations,
             "orientations per voxel: 72 * 8^l, or aligned 88, 600, ...")
      .field("threads", &MapParams::threads,
             "worker threads, 0 = all hardware threads (results identical for any value)")
      .field("simulation", &MapParams::simulation, "SimulationParams")
      .field("measures", &MapParams::measures, "MeasureParams")
      .field("weights", &MapParams::weights, "GradeWeights (default GradeWeights.defaults())")
      .field("surface", &MapParams::surface, "SurfaceScanParams")
      .field("acceptance", &MapParams::acceptance, "AcceptanceParams")
      .field("observation", &MapParams::observation, "ObservationParams")
      .value("grid", &MapParams::grid,
             "a GridSpec to use instead of the one sized from the object (e.g. another map's grid, so\n"
             "that the maps compare cell by cell); None: sized from the object. Returned as a copy:\n"
             "assign a whole GridSpec.")
      .field("max_cells", &MapParams::max_cells, "refuse grids larger than this")
      .finish();
  StructBinder<RegionParams>(m, "RegionParams",
                             "Pose regions of a plan (docs/planning.md, \"Pose regions\").")
      .field("enabled", &RegionParams::enabled, "Planner.plan computes PlanResult.regions")
      .field("connectivity", &RegionParams::connectivity, "voxel neighbours in position: 6 or 26")
      .field("samples", &RegionParams::samples, "poses drawn from each region reported and graded")
      .field("seed", &RegionParams::seed, "the samples' seed")
      .field("max_regions", &RegionParams::max_regions, "regions reported, largest first (0 = all)")
      .field("min_grade", &RegionParams::min_grade, "cells and samples of a lower grade are left out")
      .finish();
  StructBinder<PlanParams>(
      m, "PlanParams",
      "What Planner needs besides the gripper (docs/planning.md); the defaults are the CLI's.\n"
      "Angles in radians, lengths in metres, points and directions in the world frame\n"
      "(viewpoint: camera frame).")
      .field("downsample", &PlanParams::downsample, "voxel-downsample the scene first (m; 0 = every point)")
      .field("segmentation", &PlanParams::segmentation, "SegmentParams (its pick is not used)")
      .field("min_table_points", &PlanParams::min_table_points,
             "fewer points on the dominant plane: no table")
      .field("table_gap", &PlanParams::table_gap,
             "a cluster within this of the plane stands on the table (m)")
      .value("pick", &PlanParams::pick, "the object is the cluster nearest this point, or None")
      .value("cluster", &PlanParams::cluster, "the object is the cluster of this id, or None")
      .value("viewpoint", &PlanParams::viewpoint, "sensor position (camera frame), or None")
      .field("recompute_normals", &PlanParams::recompute_normals, "estimate normals even where given")
      .field("normals", &PlanParams::normals, "NormalParams")
      .field("map", &PlanParams::map, "MapParams of the object's map")
      .value("approach_direction", &PlanParams::approach_direction,
             "grasps approach within approach_cone of this direction, or None (any)")
      .field("approach_cone", &PlanParams::approach_cone, "rad; pi = off")
      .field("max_width", &PlanParams::max_width,
             "largest distance between the pads at contact (m; inf = off)")
      .field("k", &PlanParams::k, "grasps returned at most")
      .field("min_distance", &PlanParams::min_distance, "non-maximum suppression: TCP distance (m)")
      .field("min_angle", &PlanParams::min_angle, "non-maximum suppression: orientation difference (rad)")
      .field("retreat_distance", &PlanParams::retreat_distance, "retreat pose height above the grasp (m)")
      .field("frame_id", &PlanParams::frame_id, "the world frame's name")
      .field("regions", &PlanParams::regions, "RegionParams: pose regions (off by default)")
      .field("avoid_unobserved", &PlanParams::avoid_unobserved,
             "space the camera did not see is an obstacle (palm and corridor; fingers beyond "
             "unobserved_margin of the object)")
      .field("unobserved_tolerance", &PlanParams::unobserved_tolerance,
             "a point this far behind a seen surface is on it (m)")
      .field("unobserved_margin", &PlanParams::unobserved_margin,
             "the fingers may enter unseen space this near the object's box (m)")
      .finish();
}

}  // namespace graspmap::python
