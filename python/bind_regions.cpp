// The pose-level evaluator and the pose regions (docs/planning.md): 4x4 poses and (N, 3) / (N, 4)
// arrays in, PoseGrade objects or arrays out; batch grading runs without the GIL.
#include <memory>
#include <optional>
#include <string>

#include "common.hpp"
#include "graspmap/error.hpp"
#include "graspmap/planner.hpp"
#include "graspmap/pose_evaluator.hpp"
#include "graspmap/pose_regions.hpp"

namespace graspmap::python {

namespace {

// "world" or "object": which frame a pose is given in.
bool world_frame(const std::string& frame) {
  if (frame == "world") return true;
  if (frame == "object") return false;
  throw Error("frame: must be 'world' or 'object', got '" + frame + "'");
}

PoseGrade grade_one(const PoseEvaluator& e, const Eigen::Isometry3d& pose, bool world) {
  EvaluationWorkspace workspace;
  return world ? e.grade_world(pose, workspace) : e.grade(pose, workspace);
}

// Grades N poses (positions (N, 3), quaternions (N, 4) w, x, y, z): a dict of arrays.
py::dict grade_many(const PoseEvaluator& e, const DoubleArray& positions, const DoubleArray& quaternions,
                    const std::string& frame) {
  const bool world = world_frame(frame);
  const std::vector<Eigen::Vector3d> p = array_to_vectors(positions, "positions");
  if (quaternions.ndim() != 2 || quaternions.shape(1) != 4 || std::size_t(quaternions.shape(0)) != p.size())
    throw Error("quaternions: expected an (N, 4) array (w, x, y, z) with N = len(positions)");
  const auto q = quaternions.unchecked<2>();
  std::vector<PoseGrade> grades(p.size());
  {
    py::gil_scoped_release release;
    EvaluationWorkspace workspace;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const py::ssize_t r = py::ssize_t(i);
      const Eigen::Quaterniond rotation(q(r, 0), q(r, 1), q(r, 2), q(r, 3));
      if (!(std::abs(rotation.norm() - 1) <= 1e-6))
        throw Error("quaternions: row " + std::to_string(i) + " is not a unit quaternion");
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.linear() = rotation.normalized().toRotationMatrix();
      pose.translation() = p[i];
      grades[i] = world ? e.grade_world(pose, workspace) : e.grade(pose, workspace);
    }
  }
  py::array_t<bool> accepted(py::ssize_t(p.size()));
  py::array_t<double> grade(py::ssize_t(p.size())), width(py::ssize_t(p.size()));
  py::list reasons;
  for (std::size_t i = 0; i < p.size(); ++i) {
    accepted.mutable_at(py::ssize_t(i)) = grades[i].accepted();
    grade.mutable_at(py::ssize_t(i)) = grades[i].grade();
    width.mutable_at(py::ssize_t(i)) = grades[i].opening_width;
    reasons.append(pose_reason(grades[i]));
  }
  py::dict d;
  d["accepted"] = accepted, d["grade"] = grade, d["opening_width"] = width, d["reason"] = reasons;
  return d;
}

const char* collision_name(CollisionCause c) {
  switch (c) {
    case CollisionCause::Support:
      return "table";
    case CollisionCause::Object:
      return "object";
    case CollisionCause::Obstacle:
      return "other_clusters";
    default:
      return "none";
  }
}

py::array_t<std::int64_t> ids_array(const std::vector<std::int64_t>& ids) {
  py::array_t<std::int64_t> out(py::ssize_t(ids.size()));
  for (std::size_t i = 0; i < ids.size(); ++i) out.mutable_at(py::ssize_t(i)) = ids[i];
  return out;
}

std::vector<PoseRegion> py_pose_regions(const GraspMap& map,
                                        const std::optional<py::array_t<std::int64_t>>& ids,
                                        int connectivity) {
  std::vector<const MapCell*> cells;
  if (!ids) {
    for (const MapCell& c : map.cells) cells.push_back(&c);
  } else {
    for (py::ssize_t i = 0; i < ids->size(); ++i) {
      const std::int64_t id = ids->at(i);
      const auto it = std::lower_bound(map.cells.begin(), map.cells.end(), id,
                                       [](const MapCell& c, std::int64_t v) { return c.cell_id < v; });
      if (it == map.cells.end() || it->cell_id != id)
        throw Error("cell_ids: the map has no cell " + std::to_string(id));
      cells.push_back(&*it);
    }
  }
  py::gil_scoped_release release;
  return pose_regions(map, cells, connectivity);
}

}  // namespace

void bind_regions(py::module_& m) {
  py::class_<PoseGrade>(
      m, "PoseGrade",
      "How a wrist pose fared (PoseEvaluator.grade): the map's outcome, the measures, the plan's\n"
      "constraints.")
      .def_readonly("outcome", &PoseGrade::outcome, "PoseOutcome of the map's cell evaluator")
      .def_property_readonly(
          "collision", [](const PoseGrade& g) { return collision_name(g.collision); },
          "on Collision: 'table', 'object' or 'other_clusters'; else 'none'")
      .def_property_readonly("accepted", &PoseGrade::accepted, "graspable and within the constraints")
      .def_property_readonly(
          "reason", [](const PoseGrade& g) { return pose_reason(g); },
          "'accepted' or the plan's rejected key (collision_table, approach_cone, ...)")
      .def_property_readonly("grade", &PoseGrade::grade, "NaN unless Rejected or Graspable")
      .def_readonly("opening_width", &PoseGrade::opening_width, "pad distance at contact (m), NaN if none")
      .def_readonly("outside_cone", &PoseGrade::outside_cone)
      .def_readonly("too_wide", &PoseGrade::too_wide)
      .def_property_readonly(
          "cell",
          [](const PoseGrade& g) -> std::optional<MapCell> {
            if (g.outcome == PoseOutcome::Rejected || g.outcome == PoseOutcome::Graspable) return g.cell;
            return std::nullopt;
          },
          "MapCell (measures, supports, travels; object frame, cell_id -1) or None");

  py::class_<PoseEvaluator, std::shared_ptr<PoseEvaluator>>(
      m, "PoseEvaluator",
      "Grades any wrist pose as the map's cells were graded (its object, table, other clusters), then\n"
      "under the plan's approach cone and max_width. Made by Planner.pose_evaluator(result).")
      .def(
          "grade",
          [](const PoseEvaluator& e, const DoubleArray& pose, const std::string& frame) {
            const Eigen::Isometry3d t = to_isometry(pose, "pose");
            const bool world = world_frame(frame);
            py::gil_scoped_release release;
            return grade_one(e, t, world);
          },
          py::arg("pose"), py::arg("frame") = "world",
          "Grades the 4x4 frame_from_wrist (frame 'world' or 'object'): a PoseGrade.")
      .def("grade_poses", &grade_many, py::arg("positions"), py::arg("quaternions"),
           py::arg("frame") = "world",
           "Grades (N, 3) wrist positions with (N, 4) unit quaternions (w, x, y, z): a dict of arrays\n"
           "accepted (N,) bool, grade (N,), opening_width (N,) and reason (a list of N strings).")
      .def(
          "open_gripper_collision",
          [](const PoseEvaluator& e, const DoubleArray& pose) {
            return collision_name(e.open_gripper_collision_world(to_isometry(pose, "pose")));
          },
          py::arg("world_from_wrist"),
          "What the open gripper and its approach corridor meet first: 'table', 'object', 'other_clusters'\n"
          "or 'none' (world frame).")
      .def_property_readonly("world_from_object",
                             [](const PoseEvaluator& e) { return isometry_to_array(e.world_from_object()); });

  py::class_<PoseRegion>(m, "PoseRegion",
                         "A connected set of accepted cells (docs/planning.md, \"Pose regions\").")
      .def_readonly("id", &PoseRegion::id)
      .def_property_readonly("cell_ids", [](const PoseRegion& r) { return ids_array(r.cell_ids); })
      .def_property_readonly(
          "position_min", [](const PoseRegion& r) { return Eigen::Vector3d(r.position_bounds.min()); },
          "object frame (m)")
      .def_property_readonly(
          "position_max", [](const PoseRegion& r) { return Eigen::Vector3d(r.position_bounds.max()); },
          "object frame (m)")
      .def_property_readonly(
          "central_quaternion_wxyz",
          [](const PoseRegion& r) { return quaternion_to_array(r.central_rotation); },
          "mean orientation, object frame, (w, x, y, z)")
      .def_readonly("max_angle", &PoseRegion::max_angle, "rad from the mean to a cell's orientation")
      .def_readonly("best_grade", &PoseRegion::best_grade)
      .def_readonly("mean_grade", &PoseRegion::mean_grade)
      .def_readonly("best_cell_id", &PoseRegion::best_cell_id)
      .def_readonly("samples", &PoseRegion::samples)
      .def_readonly("samples_accepted", &PoseRegion::samples_accepted)
      .def_property_readonly("accepted_fraction", &PoseRegion::accepted_fraction)
      .def_readonly("sample_mean_grade", &PoseRegion::sample_mean_grade);

  py::class_<PlanRegions>(m, "PlanRegions", "A plan's pose regions (PlanResult.regions).")
      .def_readonly("params", &PlanRegions::params)
      .def_readonly("regions", &PlanRegions::regions, "the largest first")
      .def_readonly("found", &PlanRegions::found, "regions in all")
      .def_readonly("cells", &PlanRegions::cells, "their cells in all")
      .def_readonly("graded", &PlanRegions::graded, "samples graded (not with a precomputed map)");

  py::class_<RegionSampler>(
      m, "RegionSampler",
      "Seeded continuous wrist poses inside a region (object frame): sample(i) depends only\n"
      "on the seed, the region's id and i.")
      .def(py::init<const PoseRegion&, const GridSpec&, std::uint64_t>(), py::arg("region"), py::arg("grid"),
           py::arg("seed") = 1)
      .def(
          "sample", [](const RegionSampler& s, std::uint64_t i) { return isometry_to_array(s.sample(i)); },
          py::arg("index"), "the index-th sample, a 4x4 object_from_wrist")
      .def(
          "samples",
          [](const RegionSampler& s, std::uint64_t count, std::uint64_t start) {
            py::array_t<double> out({py::ssize_t(count), py::ssize_t(4), py::ssize_t(4)});
            auto a = out.mutable_unchecked<3>();
            for (std::uint64_t i = 0; i < count; ++i) {
              const Eigen::Matrix4d t = s.sample(start + i).matrix();
              for (int r = 0; r < 4; ++r)
                for (int c = 0; c < 4; ++c) a(py::ssize_t(i), r, c) = t(r, c);
            }
            return out;
          },
          py::arg("count"), py::arg("start") = 0, "samples start ... start + count - 1: (count, 4, 4)")
      .def(
          "distance",
          [](const RegionSampler& s, const DoubleArray& pose, double metres_per_radian) {
            return s.distance(to_isometry(pose, "pose"), metres_per_radian);
          },
          py::arg("object_from_wrist"), py::arg("metres_per_radian") = 0.1, "0 inside the sampled extent")
      .def_property_readonly("orientation_extent", &RegionSampler::orientation_extent);

  m.def("pose_regions", &py_pose_regions, py::arg("map"), py::arg("cell_ids") = py::none(),
        py::arg("connectivity") = 26,
        "The connected sets of the map's cells (or of those with these ids), adjacent in position\n"
        "(connectivity 6 or 26) and orientation: a list of PoseRegion, largest first, without samples.");
  m.def("orientation_neighbours", &orientation_neighbours, py::arg("orientation_count"),
        "For each rotation of orientation_grid(n), its neighbours' indices.");
}

}  // namespace graspmap::python
