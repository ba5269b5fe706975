// The Planner (docs/planning.md): numpy scene in, clusters and grasps out; planning runs without
// the GIL, with a Python progress callback and Ctrl-C as build_map.
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "common.hpp"
#include "graspmap/error.hpp"
#include "graspmap/grasp_formats.hpp"
#include "graspmap/map_query.hpp"
#include "graspmap/planner.hpp"
#include "progress_bridge.hpp"

namespace graspmap::python {

namespace {

Cloud scene_cloud(const DoubleArray& points, const std::optional<DoubleArray>& normals,
                  const std::optional<DoubleArray>& viewpoint) {
  Cloud cloud =
      make_cloud(array_to_vectors(points, "points"),
                 normals ? array_to_vectors(*normals, "normals") : std::vector<Eigen::Vector3d>{}, "scene");
  if (viewpoint) cloud.viewpoint = to_vector3(*viewpoint, "viewpoint");
  return cloud;
}

PlanResult py_plan(const Planner& planner, const DoubleArray& points,
                   const std::optional<DoubleArray>& normals, const std::optional<DoubleArray>& viewpoint,
                   const std::optional<DoubleArray>& world_from_camera, const py::object& progress) {
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    throw py::type_error("Planner.plan: progress must be a callable (stage, done, total) -> bool, or None");
  const Cloud cloud = scene_cloud(points, normals, viewpoint);
  const Eigen::Isometry3d pose = world_from_camera ? to_isometry(*world_from_camera, "world_from_camera")
                                                   : Eigen::Isometry3d::Identity();
  ProgressBridge bridge(progress);
  try {
    py::gil_scoped_release release;
    return planner.plan(cloud, pose, std::ref(bridge));
  } catch (const Cancelled&) {
    if (bridge.error()) throw *bridge.error();
    throw;
  }
}

PlanResult py_plan_with_map(const Planner& planner, const DoubleArray& points, const GraspMap& map,
                            const DoubleArray& world_from_model, const std::optional<DoubleArray>& normals,
                            const std::optional<DoubleArray>& world_from_camera) {
  const Cloud cloud = scene_cloud(points, normals, std::nullopt);
  const Eigen::Isometry3d camera = world_from_camera ? to_isometry(*world_from_camera, "world_from_camera")
                                                     : Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d model = to_isometry(world_from_model, "world_from_model");
  py::gil_scoped_release release;
  return planner.plan_with_map(cloud, camera, map, model);
}

PlanResult py_query(const MapQuery& query, const DoubleArray& world_from_object,
                    const std::optional<SupportPlane>& table, const std::optional<DoubleArray>& obstacles) {
  const Eigen::Isometry3d pose = to_isometry(world_from_object, "world_from_object");
  const std::vector<Eigen::Vector3d> points =
      obstacles ? array_to_vectors(*obstacles, "obstacles") : std::vector<Eigen::Vector3d>{};
  PlanResult result;
  result.frame_id = query.params().frame_id;
  py::gil_scoped_release release;
  query.query(pose, table, points, result);
  return result;
}

std::vector<PlanResult> py_plan_all(const Planner& planner, const DoubleArray& points,
                                    const std::optional<DoubleArray>& normals,
                                    const std::optional<DoubleArray>& viewpoint,
                                    const std::optional<DoubleArray>& world_from_camera) {
  const Cloud cloud = scene_cloud(points, normals, viewpoint);
  const Eigen::Isometry3d pose = world_from_camera ? to_isometry(*world_from_camera, "world_from_camera")
                                                   : Eigen::Isometry3d::Identity();
  py::gil_scoped_release release;
  return planner.plan_all(cloud, pose);
}

PlanResult py_segment(const Planner& planner, const DoubleArray& points,
                      const std::optional<DoubleArray>& normals,
                      const std::optional<DoubleArray>& world_from_camera) {
  const Cloud cloud = scene_cloud(points, normals, std::nullopt);
  const Eigen::Isometry3d pose = world_from_camera ? to_isometry(*world_from_camera, "world_from_camera")
                                                   : Eigen::Isometry3d::Identity();
  py::gil_scoped_release release;
  return planner.segment(cloud, pose);
}

template <class T>
py::array_t<double> stacked(const std::vector<T>& items,
                            const std::function<Eigen::Vector3d(const T&)>& get) {
  std::vector<Eigen::Vector3d> v;
  v.reserve(items.size());
  for (const T& item : items) v.push_back(get(item));
  return vectors_to_array(v);
}

py::array_t<double> graspnet_rows(const PlanResult& result, const GripperModel& gripper) {
  py::array_t<double> out({py::ssize_t(result.grasps.size()), py::ssize_t(17)});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < result.grasps.size(); ++i) {
    const GraspnetRow row = graspnet_row(result.grasps[i], gripper, result.chosen);
    for (std::size_t j = 0; j < row.size(); ++j) a(py::ssize_t(i), py::ssize_t(j)) = row[j];
  }
  return out;
}

py::dict gpd_dict(const PlannedGrasp& grasp) {
  const GpdGrasp g = gpd_grasp(grasp);
  py::dict d;
  d["position"] = g.position, d["approach"] = g.approach, d["binormal"] = g.binormal, d["axis"] = g.axis;
  d["sample"] = g.sample, d["width"] = g.width, d["score"] = g.score;
  return d;
}

// The conversions of docs/conventions.md, "Other tools' grasp frames".
void bind_formats(py::module_& m) {
  m.def("graspnet_rows", &graspnet_rows, py::arg("result"), py::arg("gripper"),
        "The grasps of a PlanResult as graspnetAPI Grasp arrays, (k, 17) float64: score, width, height,\n"
        "depth, rotation (9, row-major; columns approach, closing, approach x closing), translation (the\n"
        "TCP), object id (the cluster). graspnetAPI.GraspGroup takes it as grasp_group_array.");
  m.def(
      "wrist_from_graspnet",
      [](const DoubleArray& row, const DoubleArray& tcp_wrist) {
        const auto r = row.unchecked<1>();
        if (r.shape(0) != 17) throw Error("wrist_from_graspnet: row must hold 17 numbers");
        GraspnetRow g{};
        for (std::size_t j = 0; j < g.size(); ++j) g[j] = r(py::ssize_t(j));
        return isometry_to_array(world_from_wrist_of_graspnet(g, to_vector3(tcp_wrist, "tcp_wrist")));
      },
      py::arg("row"), py::arg("tcp_wrist"),
      "The 4x4 world_from_wrist of a graspnet row whose TCP lies at tcp_wrist in the wrist frame.");
  m.def("gpd_grasp", &gpd_dict, py::arg("grasp"),
        "GPD's fields of a PlannedGrasp: position (the hand's bottom centre = the wrist origin), approach,\n"
        "binormal (closing), axis, width, score, sample (the TCP), world frame.");
  m.def(
      "open_width", [](const GripperModel& g) { return open_width(g); }, py::arg("gripper"),
      "The largest distance between two pad face centres, open.");
}

}  // namespace

void bind_planning(py::module_& m) {
  py::class_<SceneCluster>(m, "SceneCluster", "One cluster of the scene (world frame).")
      .def_readonly("id", &SceneCluster::id)
      .def_readonly("points", &SceneCluster::points, "point count")
      .def_property_readonly("centroid", [](const SceneCluster& c) { return Eigen::Vector3d(c.centroid); })
      .def_property_readonly(
          "extent", [](const SceneCluster& c) { return Eigen::Vector3d(c.extent); },
          "side lengths of its world-axis bounding box (m)")
      .def_readonly("height", &SceneCluster::height, "its lowest point's height above the table (m)")
      .def_readonly("camera_distance", &SceneCluster::camera_distance,
                    "its nearest point's distance from the camera")
      .def_readonly("on_table", &SceneCluster::on_table);

  py::class_<PlannedGrasp>(
      m, "PlannedGrasp",
      "One grasp: poses as 4x4 frame_from_wrist matrices (z = approach, x = closing of finger 1).")
      .def_readonly("cell", &PlannedGrasp::cell, "the map cell (object frame, measures)")
      .def_readonly("score", &PlannedGrasp::score)
      .def_property_readonly("world_from_wrist",
                             [](const PlannedGrasp& g) { return isometry_to_array(g.world_from_wrist); })
      .def_property_readonly("object_from_wrist",
                             [](const PlannedGrasp& g) { return isometry_to_array(g.object_from_wrist); })
      .def_property_readonly("camera_from_wrist",
                             [](const PlannedGrasp& g) { return isometry_to_array(g.camera_from_wrist); })
      .def_property_readonly("world_from_pregrasp",
                             [](const PlannedGrasp& g) { return isometry_to_array(g.world_from_pregrasp); })
      .def_property_readonly("world_from_retreat",
                             [](const PlannedGrasp& g) { return isometry_to_array(g.world_from_retreat); })
      .def_property_readonly(
          "quaternion_wxyz",
          [](const PlannedGrasp& g) {
            return quaternion_to_array(Eigen::Quaterniond(g.world_from_wrist.linear()));
          },
          "world-frame wrist orientation, (w, x, y, z)")
      .def_property_readonly("tcp", [](const PlannedGrasp& g) { return Eigen::Vector3d(g.tcp); })
      .def_readonly("opening_width", &PlannedGrasp::opening_width)
      .def_property_readonly("approach", [](const PlannedGrasp& g) { return Eigen::Vector3d(g.approach); })
      .def_property_readonly("closing", [](const PlannedGrasp& g) { return Eigen::Vector3d(g.closing); })
      .def_property_readonly(
          "tcp_wrist", [](const PlannedGrasp& g) { return tcp_in_wrist(g); }, "the TCP in the wrist frame");

  py::class_<PlanResult>(m, "PlanResult", "What Planner.plan found: the scene, the object's map, the grasps.")
      .def_readonly("frame_id", &PlanResult::frame_id)
      .def_property_readonly("world_from_camera",
                             [](const PlanResult& r) { return isometry_to_array(r.world_from_camera); })
      .def_readonly("scene_points", &PlanResult::scene_points)
      .def_readonly("table", &PlanResult::table, "SupportPlane, world frame, normal toward the camera")
      .def_readonly("table_points", &PlanResult::table_points)
      .def_readonly("clusters", &PlanResult::clusters)
      .def_readonly("chosen", &PlanResult::chosen, "the object's cluster id")
      .def_readonly("chosen_by", &PlanResult::chosen_by)
      .def_readonly("obstacle_points", &PlanResult::obstacle_points)
      .def_readonly("map", &PlanResult::map, "the object's GraspMap (input frame = world)")
      .def_readonly("grasps", &PlanResult::grasps, "best first")
      .def_property_readonly(
          "tcps",
          [](const PlanResult& r) {
            return stacked<PlannedGrasp>(r.grasps, [](const PlannedGrasp& g) { return g.tcp; });
          },
          "(k, 3) TCPs, world frame")
      .def_property_readonly(
          "rejected",
          [](const PlanResult& r) {
            const OutcomeCounts& o = r.map.outcomes;
            py::dict d;
            d["collision_table"] = o.collision_support;
            d["collision_object"] = o.collision_object;
            d["collision_other_clusters"] = o.collision_obstacle;
            d["too_few_contacts"] = o.too_few_contacts;
            d["acceptance"] = o.rejected_support + o.rejected_friction_cone + o.rejected_centroid_distance +
                              o.rejected_push + o.rejected_friction_load;
            d["approach_cone"] = r.counts.outside_cone;
            d["max_width"] = r.counts.too_wide;
            d["finger_swapped_twins"] = r.counts.twins;
            d["suppressed"] = r.counts.suppressed;
            d["beyond_k"] = r.counts.beyond_k;
            d["not_examined"] = r.counts.not_examined;
            d["unobserved"] = r.counts.unobserved;
            return d;
          },
          "rejected candidates by reason")
      .def_readonly("hint", &PlanResult::hint, "why there is no grasp ('' when there are)")
      .def_readonly("regions", &PlanResult::regions, "PlanRegions with params.regions.enabled, else None")
      .def_readonly("timings", &PlanResult::timings);

  py::class_<Planner>(m, "Planner", "Grasps on the object of a table scene (docs/planning.md).")
      .def(py::init<GripperModel, PlanParams>(), py::arg("gripper"), py::arg("params") = PlanParams{},
           "Checks and copies the parameters and the gripper (later changes to them do not affect it).")
      .def("plan", &py_plan, py::arg("points"), py::arg("normals") = py::none(),
           py::arg("viewpoint") = py::none(), py::arg("world_from_camera") = py::none(),
           py::arg("progress") = py::none(),
           "Plans on a scene given as (N, 3) points in the camera frame (optional (N, 3) normals and a\n"
           "viewpoint, camera frame) placed by the 4x4 world_from_camera (default identity). The GIL\n"
           "is released while planning; progress(stage, done, total) as build_map's; returns a PlanResult.")
      .def("segment", &py_segment, py::arg("points"), py::arg("normals") = py::none(),
           py::arg("world_from_camera") = py::none(),
           "Only the table and the clusters (and the object chosen) of the scene: a PlanResult without\n"
           "a map or grasps.")
      .def("plan_all", &py_plan_all, py::arg("points"), py::arg("normals") = py::none(),
           py::arg("viewpoint") = py::none(), py::arg("world_from_camera") = py::none(),
           "plan() for every cluster on the table (segmented once): a list of PlanResult in cluster id\n"
           "order; a cluster that cannot be planned has no grasps and the error as its hint.")
      .def("plan_with_map", &py_plan_with_map, py::arg("points"), py::arg("map"), py::arg("world_from_model"),
           py::arg("normals") = py::none(), py::arg("world_from_camera") = py::none(),
           "Plans with a precomputed GraspMap (built with this planner's gripper) placed by the 4x4\n"
           "world_from_model (the pose of the map's input frame, the model file's, in the world): the\n"
           "scene's table and clusters as plan(), then only the query (MapQuery). GIL released.")
      .def(
          "pose_evaluator",
          [](const Planner& p, const PlanResult& r) {
            return std::const_pointer_cast<PoseEvaluator>(p.pose_evaluator(r));
          },
          py::arg("result"),
          "A PoseEvaluator for the result's object, table and other clusters, under this planner's\n"
          "constraints (world frame = the result's). Not for a plan from a precomputed map.")
      .def_property_readonly("params", [](const Planner& p) { return p.params(); });

  py::class_<MapQuery>(m, "MapQuery",
                       "A precomputed map ready for queries: its cells best first, the gripper's boxes.\n"
                       "Keeps a reference to the map.")
      .def(py::init<const GraspMap&, GripperModel, PlanParams>(), py::arg("map"), py::arg("gripper"),
           py::arg("params") = PlanParams{}, py::keep_alive<1, 2>())
      .def("query", &py_query, py::arg("world_from_object"), py::arg("table") = py::none(),
           py::arg("obstacles") = py::none(),
           "The map's cells placed at the 4x4 world_from_object (the map's object frame in the world),\n"
           "clear of the table (SupportPlane, world frame) and the (N, 3) obstacle points (world), under\n"
           "the approach cone, thinned, the k best: a PlanResult (grasps, rejected, hint). GIL released.");
  bind_formats(m);
}

}  // namespace graspmap::python
