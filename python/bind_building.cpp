// Map building without the GIL (build_map, with a Python progress callback and Ctrl-C), the grid
// of a map (map_grid) and the pose-level evaluator (CellEvaluator).
#include <chrono>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "common.hpp"
#include "graspmap/error.hpp"
#include "graspmap/gripper.hpp"
#include "graspmap/map_builder.hpp"
#include "graspmap/object_model.hpp"
#include "progress_bridge.hpp"

namespace graspmap::python {

namespace {

GraspMap py_build_map(const std::shared_ptr<ObjectModel>& object, const GripperModel& gripper,
                      const MapParams& params, const py::object& progress) {
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    throw py::type_error("build_map: progress must be a callable (stage, done, total) -> bool, or None");
  // Copies taken under the GIL: Python may change the originals while the map is built.
  const GripperModel g = gripper;  // NOLINT(performance-unnecessary-copy-initialization)
  const MapParams p = params;      // NOLINT(performance-unnecessary-copy-initialization)
  ProgressBridge bridge(progress);
  try {
    py::gil_scoped_release release;
    return build_map(*object, g, p, std::ref(bridge));
  } catch (const Cancelled&) {
    if (bridge.error()) throw *bridge.error();  // the callback's exception (or KeyboardInterrupt)
    throw;
  }
}

/// CellEvaluator with what it refers to (the object, a private copy of the gripper and the
/// parameters) and one EvaluationWorkspace. Calls on one evaluator are serialised by a mutex and
/// run without the GIL; evaluators used from different threads run in parallel.
class Evaluator {
 public:
  Evaluator(std::shared_ptr<ObjectModel> object, GripperModel gripper, const std::optional<GridSpec>& grid,
            MapParams params)
      : object_(std::move(object)), gripper_(std::move(gripper)), params_(std::move(params)) {
    py::gil_scoped_release release;
    const GridSpec g = grid ? *grid : map_grid(*object_, gripper_, params_);
    evaluator_ = std::make_unique<CellEvaluator>(*object_, gripper_, g, params_);
  }

  py::tuple evaluate_pose(const Eigen::Isometry3d& pose) {
    MapCell cell;
    PoseOutcome outcome;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mutex_);
      outcome = evaluator_->evaluate_pose(pose, workspace_, cell);
    }
    return result(outcome, cell);
  }

  py::tuple evaluate_pose(const Eigen::Vector3d& position, const Eigen::Quaterniond& rotation) {
    MapCell cell;
    PoseOutcome outcome;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mutex_);
      outcome = evaluator_->evaluate_pose(position, rotation, workspace_, cell);
    }
    return result(outcome, cell);
  }

  py::tuple evaluate_poses(const std::vector<Eigen::Vector3d>& positions, const DoubleArray& quaternions) {
    if (quaternions.ndim() != 2 || quaternions.shape(1) != 4 ||
        std::size_t(quaternions.shape(0)) != positions.size())
      throw py::value_error(
          "evaluate_poses: expected positions (N, 3) and quaternions (N, 4) with the same N");
    auto qa = quaternions.unchecked<2>();
    std::vector<Eigen::Quaterniond> rotations;
    for (py::ssize_t i = 0; i < quaternions.shape(0); ++i) {
      rotations.emplace_back(qa(i, 0), qa(i, 1), qa(i, 2), qa(i, 3));
      check_rotation(rotations.back(), "evaluate_poses");
    }
    const auto n = py::ssize_t(positions.size());
    py::array_t<std::int8_t> outcomes(n);
    py::array_t<double> measures({n, py::ssize_t(kMeasureCount)});
    std::int8_t* o = outcomes.mutable_data();
    double* mv = measures.mutable_data();
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mutex_);
      MapCell cell;
      for (py::ssize_t i = 0; i < n; ++i) {
        const PoseOutcome outcome =
            evaluator_->evaluate_pose(positions[std::size_t(i)], rotations[std::size_t(i)], workspace_, cell);
        o[i] = std::int8_t(outcome);
        const bool has = outcome == PoseOutcome::Rejected || outcome == PoseOutcome::Graspable;
        for (int j = 0; j < kMeasureCount; ++j)
          mv[i * kMeasureCount + j] =
              has ? cell.measures[std::size_t(j)] : std::numeric_limits<double>::quiet_NaN();
      }
    }
    return py::make_tuple(outcomes, measures);
  }

  py::tuple evaluate_cell(std::int64_t cell_id) {
    const GridSpec& g = evaluator_->grid();
    if (cell_id < 0 || cell_id >= g.cell_count())
      throw py::index_error("cell_id " + std::to_string(cell_id) + " outside the grid (" +
                            std::to_string(g.cell_count()) + " cells)");
    MapCell cell;
    bool graspable = false, collision_free = false;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mutex_);
      graspable = evaluator_->evaluate(cell_id, workspace_, cell, collision_free);
    }
    return py::make_tuple(graspable, collision_free, graspable ? py::cast(cell) : py::none());
  }

  static void check_rotation(const Eigen::Quaterniond& q, const char* what) {
    if (!q.coeffs().allFinite() || !(q.norm() > 0))
      throw py::value_error(std::string(what) + ": the quaternion must be finite and non-zero");
  }

  const CellEvaluator& evaluator() const { return *evaluator_; }
  const std::shared_ptr<ObjectModel>& object() const { return object_; }
  const GripperModel& gripper() const { return gripper_; }
  const MapParams& params() const { return params_; }

 private:
  static py::tuple result(PoseOutcome outcome, const MapCell& cell) {
    const bool has = outcome == PoseOutcome::Rejected || outcome == PoseOutcome::Graspable;
    return py::make_tuple(outcome, has ? py::cast(cell) : py::none());
  }

  std::shared_ptr<ObjectModel> object_;
  GripperModel gripper_;
  MapParams params_;
  std::unique_ptr<CellEvaluator> evaluator_;  // refers to object_, gripper_ (and copies params_)
  std::mutex mutex_;
  EvaluationWorkspace workspace_;
};

}  // namespace

void bind_building(py::module_& m) {
  m.def(
      "map_grid",
      [](const std::shared_ptr<ObjectModel>& object, const GripperModel& gripper, const MapParams& params) {
        return map_grid(*object, gripper, params);
      },
      py::arg("object"), py::arg("gripper"), py::arg_v("params", MapParams{}, "MapParams()"),
      "The GridSpec a map of this object with this gripper uses: params.grid when set (checked),\n"
      "else the object's bounds grown by the gripper's reach. Raises graspmap.Error.");

  m.def("build_map", &py_build_map, py::arg("object"), py::arg("gripper"),
        py::arg_v("params", MapParams{}, "MapParams()"), py::arg("progress") = py::none(),
        "Builds the map of `object` (ObjectModel) with `gripper` (GripperModel) and `params` (MapParams).\n"
        "Deterministic: the same cells, bit for bit, for any params.threads, and the same as\n"
        "`graspmap compute` with the same settings. The map's input_file/input_hash are left empty.\n\n"
        "The GIL is released while the map is built, so other Python threads keep running.\n"
        "progress: None, or a callable progress(stage, done, total) called now and then (from a\n"
        "worker thread, never concurrently, with the GIL held only for the call) with the stage's\n"
        "name, 'candidates' (surface scan only: orientations scanned) then 'evaluation' (cells\n"
        "evaluated), and its work done of total: each stage starts at done = 0 and ends at\n"
        "done = total. Return False to cancel (None or a true value continues). Cancelling raises\n"
        "graspmap.Cancelled ('evaluation cancelled'); an exception raised in the callback\n"
        "(KeyboardInterrupt included)\n"
        "cancels the build and is re-raised as is. Ctrl-C also cancels a build without a callback\n"
        "(the calling thread checks for signals every 0.1 s while it reports) and raises KeyboardInterrupt.\n"
        "Raises graspmap.Error for bad parameters.");

  py::class_<Evaluator>(
      m, "CellEvaluator",
      "Evaluates wrist poses as build_map does (simulation, measures, acceptance), at grid cells or\n"
      "at any pose between them, e.g. a planner's candidates. At a map cell's pose it gives that\n"
      "cell's values bit for bit.\n\n"
      "Each evaluator owns one EvaluationWorkspace (scratch memory). Its methods release the GIL;\n"
      "calls on the SAME evaluator from several threads are serialised by a lock (an evaluator is\n"
      "not a parallel resource): make one evaluator per thread to evaluate in parallel.")
      .def(py::init([](std::shared_ptr<ObjectModel> object, const GripperModel& gripper,
                       const std::optional<GridSpec>& grid, const MapParams& params) {
             return std::make_unique<Evaluator>(std::move(object), gripper, grid, params);
           }),
           py::arg("object"), py::arg("gripper"), py::arg("grid") = py::none(),
           py::arg_v("params", MapParams{}, "MapParams()"),
           "CellEvaluator(object, gripper, grid=None, params=MapParams()): grid None = map_grid(object,\n"
           "gripper, params). Use the map's grid and the map's params to reproduce a map's cells. The\n"
           "gripper and params are copied; the object is shared.")
      .def(
          "evaluate_pose",
          [](Evaluator& e, const DoubleArray& position, const DoubleArray& quaternion) {
            const Eigen::Quaterniond q = to_quaternion(quaternion, "evaluate_pose: quaternion");
            Evaluator::check_rotation(q, "evaluate_pose");
            return e.evaluate_pose(to_vector3(position, "evaluate_pose: position"), q);
          },
          py::arg("position"), py::arg("quaternion"),
          "Evaluates the wrist at `position` (3,) (wrist origin, object frame, m) with orientation\n"
          "`quaternion` (4,) in (w, x, y, z) order (normalised here). Returns (PoseOutcome, cell):\n"
          "cell is a MapCell (cell_id -1) with the measures, supports and travels for Rejected and\n"
          "Graspable, None for Collision and TooFewContacts.")
      .def(
          "evaluate_pose",
          [](Evaluator& e, const DoubleArray& pose) {
            return e.evaluate_pose(to_isometry(pose, "evaluate_pose: pose"));
          },
          py::arg("pose"), "The same for a 4x4 object_from_wrist matrix.")
      .def(
          "evaluate_poses",
          [](Evaluator& e, const DoubleArray& positions, const DoubleArray& quaternions) {
            return e.evaluate_poses(array_to_vectors(positions, "evaluate_poses: positions"), quaternions);
          },
          py::arg("positions"), py::arg("quaternions"),
          "Evaluates N poses in one call: positions (N, 3), quaternions (N, 4) in (w, x, y, z) order.\n"
          "Returns (outcomes, measures): outcomes (N,) int8 PoseOutcome values (PoseOutcome(int(o))),\n"
          "measures (N, MEASURE_COUNT) float64, NaN rows for Collision and TooFewContacts.")
      .def("evaluate_cell", &Evaluator::evaluate_cell, py::arg("cell_id"),
           "Evaluates a grid cell as build_map does: (graspable, collision_free, MapCell or None).")
      .def_property_readonly(
          "grid", [](const Evaluator& e) { return e.evaluator().grid(); }, "the GridSpec")
      .def_property_readonly(
          "orientations",
          [](const Evaluator& e) {
            const auto& q = e.evaluator().orientations();
            return quaternions_to_array(
                q.size(), [&](std::size_t i) -> const auto& { return q[i]; });
          },
          "(orientation_count, 4) the grid's orientations in (w, x, y, z) order")
      .def_property_readonly(
          "applies_acceptance", [](const Evaluator& e) { return e.evaluator().applies_acceptance(); },
          "whether params.acceptance is applied (always for complete objects)")
      .def_property_readonly(
          "has_observation", [](const Evaluator& e) { return e.evaluator().observation() != nullptr; },
          "whether unobserved flags are computed (single-view object with observation enabled)")
      .def_property_readonly("object", [](const Evaluator& e) { return e.object(); })
      .def_property_readonly(
          "gripper", [](const Evaluator& e) { return e.gripper(); }, "the evaluator's gripper (a copy)")
      .def_property_readonly(
          "params", [](const Evaluator& e) { return e.params(); }, "the evaluator's MapParams (a copy)");
}

}  // namespace graspmap::python
