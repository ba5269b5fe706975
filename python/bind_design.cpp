// Gripper design studies (docs/design.md): load_design, run_design and run_design_physics without
// the GIL (progress over the batch, Ctrl-C), write_design_summary, and the metrics of a map.
#include <string>

#include "common.hpp"
#include "graspmap/design.hpp"
#include "graspmap/design_physics.hpp"
#include "graspmap/error.hpp"
#include "progress_bridge.hpp"

namespace graspmap::python {

namespace {

DesignLoadOptions load_options(const std::optional<std::string>& dir) {
  DesignLoadOptions o;
  if (dir)
    o.gripper_dir = *dir;
  else if (const auto shipped = gripper_dir())
    o.gripper_dir = *shipped;
  return o;
}

DesignRun py_run_design(const DesignStudy& study, const std::string& out_dir, int rank, int ranks,
                        int threads, const py::object& progress) {
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    throw py::type_error("run_design: progress must be a callable (stage, done, total) -> bool, or None");
  const DesignStudy s = study;  // NOLINT(performance-unnecessary-copy-initialization): taken under the GIL
  ProgressBridge bridge(progress);
  DesignRunOptions options;
  options.rank = rank;
  options.ranks = ranks;
  options.threads = threads;
  options.progress = std::ref(bridge);
  try {
    py::gil_scoped_release release;
    return run_design(s, out_dir, options);
  } catch (const Cancelled&) {
    if (bridge.error()) throw *bridge.error();
    throw;
  }
}

DesignRun py_run_design_physics(const DesignStudy& study, const std::string& out_dir, const DesignRun& run,
                                int threads, const py::object& progress) {
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    throw py::type_error(
        "run_design_physics: progress must be a callable (stage, done, total) -> bool, or None");
  const DesignStudy s = study;  // NOLINT(performance-unnecessary-copy-initialization): taken under the GIL
  DesignRun out = run;
  ProgressBridge bridge(progress);
  DesignRunOptions options;
  options.threads = threads;
  options.progress = std::ref(bridge);
  try {
    py::gil_scoped_release release;
    run_design_physics(s, out_dir, out, options);
  } catch (const Cancelled&) {
    if (bridge.error()) throw *bridge.error();
    throw;
  }
  return out;
}

}  // namespace

void bind_design(py::module_& m) {
  py::class_<DesignMetricParams> params(m, "DesignMetricParams",
                                        "The design metrics' settings (docs/design.md, \"Metrics\").");
  params.def_readwrite("grade", &DesignMetricParams::grade, "a good cell has grade >= this")
      .def_readwrite("k", &DesignMetricParams::k, "an object is covered with >= k good cells")
      .def_readwrite("top", &DesignMetricParams::top,
                     "epsilon_top averages epsilon_l1 over this many best cells")
      .def_readwrite("approach_bands", &DesignMetricParams::approach_bands, "approach bins: bands in z")
      .def_readwrite("approach_sectors", &DesignMetricParams::approach_sectors,
                     "approach bins: azimuth sectors")
      .def_readwrite("orientation_neighbours", &DesignMetricParams::orientation_neighbours,
                     "nearest grid rotations counted as a cell's orientation neighbours");
  add_struct_protocol(params,
                      {"grade", "k", "top", "approach_bands", "approach_sectors", "orientation_neighbours"});

  py::class_<MapMetrics>(m, "MapMetrics", "The design metrics of one map (docs/design.md).")
      .def_readonly("cells_collision_free", &MapMetrics::cells_collision_free)
      .def_readonly("cells_graspable", &MapMetrics::cells_graspable)
      .def_readonly("graspable_share", &MapMetrics::graspable_share)
      .def_readonly("good_cells", &MapMetrics::good_cells)
      .def_readonly("covered", &MapMetrics::covered)
      .def_readonly("approach_coverage", &MapMetrics::approach_coverage)
      .def_readonly("pose_tolerance", &MapMetrics::pose_tolerance, "NaN: no good cell")
      .def_readonly("epsilon_top", &MapMetrics::epsilon_top, "NaN: no cell or epsilon not computed")
      .def_readonly("best_grade", &MapMetrics::best_grade);
  py::class_<DesignAggregate>(m, "DesignAggregate", "The metrics over one design's objects.")
      .def_readonly("objects", &DesignAggregate::objects)
      .def_readonly("objects_failed", &DesignAggregate::objects_failed)
      .def_readonly("object_coverage", &DesignAggregate::object_coverage)
      .def_readonly("graspable_cells", &DesignAggregate::graspable_cells)
      .def_readonly("graspable_share", &DesignAggregate::graspable_share)
      .def_readonly("good_cells", &DesignAggregate::good_cells)
      .def_readonly("approach_coverage", &DesignAggregate::approach_coverage)
      .def_readonly("pose_tolerance", &DesignAggregate::pose_tolerance)
      .def_readonly("epsilon_top", &DesignAggregate::epsilon_top)
      .def_readonly("physics_trials", &DesignAggregate::physics_trials)
      .def_readonly("physics_successes", &DesignAggregate::physics_successes)
      .def_readonly("physics_failed", &DesignAggregate::physics_failed, "objects whose trials failed")
      .def_readonly(
          "physics_success", &DesignAggregate::physics_success,
          "mean success rate over the objects, an object without cells counting 0 (NaN: no physics)")
      .def_readonly("physics_success_tried", &DesignAggregate::physics_success_tried,
                    "mean success rate over the objects with trials");
  py::class_<DesignPhysicsParams>(m, "DesignPhysicsParams", "The design file's physics: section.")
      .def_readonly("trials", &DesignPhysicsParams::trials, "cells tried per map (0: no physics)")
      .def_readonly("seed", &DesignPhysicsParams::seed)
      .def_readonly("table", &DesignPhysicsParams::table)
      .def_property_readonly(
          "physics",
          [](const DesignPhysicsParams& p) {
            py::dict d;
            for (const auto& f : physics_param_fields()) d[f.name] = f.get(p.physics);
            return d;
          },
          "the protocol: {PhysicsParams field: value} (friction and object_mass: the map's unless given)")
      .def_readonly("friction_given", &DesignPhysicsParams::friction_given)
      .def_readonly("mass_given", &DesignPhysicsParams::mass_given)
      .def_readonly("concavity", &DesignPhysicsParams::concavity)
      .def_readonly("piece_depth", &DesignPhysicsParams::piece_depth);
  py::class_<DesignPhysicsResult>(m, "DesignPhysicsResult", "The physics trials of one job.")
      .def_readonly("file", &DesignPhysicsResult::file, "physics/<map key>-<settings hash>.json")
      .def_readonly("reused", &DesignPhysicsResult::reused, "read from the cache, no trial run")
      .def_readonly("top_cells", &DesignPhysicsResult::top_cells)
      .def_readonly("trials", &DesignPhysicsResult::trials)
      .def_readonly("feasible", &DesignPhysicsResult::feasible)
      .def_readonly("successes", &DesignPhysicsResult::successes)
      .def_readonly("success_rate", &DesignPhysicsResult::success_rate, "NaN: no trial")
      .def_readonly("error", &DesignPhysicsResult::error)
      .def_readonly("seconds", &DesignPhysicsResult::seconds);

  py::class_<DesignVariant>(m, "DesignVariant", "One gripper variant of a study.")
      .def_readonly("name", &DesignVariant::name)
      .def_readonly("source", &DesignVariant::source, "the gripper file")
      .def_readonly("gripper", &DesignVariant::gripper)
      .def_readonly("swept", &DesignVariant::swept, "{gripper YAML key path: value}");
  py::class_<DesignObject>(m, "DesignObject", "One object of a study.")
      .def_readonly("path", &DesignObject::path)
      .def_readonly("name", &DesignObject::name, "the path relative to the design file's folder")
      .def_readonly("mass", &DesignObject::mass, "kg, or None")
      .def_readonly("file_hash", &DesignObject::file_hash)
      .def_readonly("collision", &DesignObject::collision,
                    "the trials' collision model: 'pieces', 'convex-hull' or a hull folder");
  py::class_<DesignJob>(m, "DesignJob", "One (design, object) map of a study.")
      .def_readonly("design", &DesignJob::design)
      .def_readonly("object", &DesignJob::object)
      .def_readonly("key", &DesignJob::key, "16 hex digits: the content hash")
      .def_readonly("map_file", &DesignJob::map_file, "maps/<key>.h5, relative to the output folder");
  py::class_<DesignStudy>(m, "DesignStudy", "A validated design file (load_design).")
      .def_readonly("source", &DesignStudy::source)
      .def_readonly("designs", &DesignStudy::designs)
      .def_readonly("objects", &DesignStudy::objects)
      .def_readonly("map", &DesignStudy::map, "the map settings (MapParams)")
      .def_readwrite("metrics", &DesignStudy::metrics, "DesignMetricParams")
      .def_readonly("physics", &DesignStudy::physics, "DesignPhysicsParams")
      .def("jobs", &design_jobs, "Every job, object by object, designs in order.");
  py::class_<DesignJobResult>(m, "DesignJobResult", "What became of one job.")
      .def_readonly("job", &DesignJobResult::job)
      .def_property_readonly(
          "status", [](const DesignJobResult& r) { return std::string(to_string(r.status)); },
          "'computed', 'reused' or 'failed'")
      .def_readonly("error", &DesignJobResult::error, "the one-line reason of a failure")
      .def_readonly("seconds", &DesignJobResult::seconds)
      .def_readonly("metrics", &DesignJobResult::metrics)
      .def_readonly("physics", &DesignJobResult::physics, "DesignPhysicsResult, or None");
  py::class_<DesignRun>(m, "DesignRun", "The results of run_design.")
      .def_readonly("jobs", &DesignRun::jobs)
      .def_readonly("computed", &DesignRun::computed, "maps computed by this run")
      .def_readonly("reused", &DesignRun::reused, "maps found in the cache")
      .def_readonly("failed", &DesignRun::failed);

  m.def(
      "load_design",
      [](const std::string& path, const std::optional<std::string>& dir) {
        return load_design(path, load_options(dir));
      },
      py::arg("path"), py::arg("gripper_dir") = py::none(),
      "Reads and validates a design file (docs/design.md); bare gripper names resolve in gripper_dir\n"
      "(default: the shipped grippers). Raises graspmap.Error naming the file and the field.");
  m.def(
      "parse_design",
      [](const std::string& text, const std::string& source, const std::string& folder,
         const std::optional<std::string>& dir) {
        return parse_design(text, source, folder, load_options(dir));
      },
      py::arg("text"), py::arg("source") = "<string>", py::arg("folder") = "",
      py::arg("gripper_dir") = py::none(),
      "Parses design file text; relative paths resolve against `folder`.");
  m.def("run_design", &py_run_design, py::arg("study"), py::arg("out_dir"), py::arg("rank") = 0,
        py::arg("ranks") = 1, py::arg("threads") = -1, py::arg("progress") = py::none(),
        "Computes (or reuses from out_dir/maps) every map of this rank's jobs, without the GIL.\n"
        "progress: None or progress(stage, done, total) -> bool (stage 'design maps'); False or\n"
        "Ctrl-C cancels. A job that fails is recorded (status 'failed') and the batch goes on.");
  m.def("run_design_physics", &py_run_design_physics, py::arg("study"), py::arg("out_dir"), py::arg("run"),
        py::arg("threads") = -1, py::arg("progress") = py::none(),
        "The physics success (docs/design.md): the study's physics.trials trials on a seeded sample of\n"
        "each map's top 10 % cells, cached in out_dir/physics; returns a copy of run with each job's\n"
        "physics set. Without the GIL; progress(stage 'physics trials', done, total) -> bool.");
  m.def("design_physics_key", &design_physics_key, py::arg("study"), py::arg("job"),
        "The hash of a job's trial settings (its cache file's second part).");
  m.def("design_job_key", &design_job_key, py::arg("study"), py::arg("design"), py::arg("object"),
        "The content hash naming the map of (design, object).");
  m.def("write_design_summary", &write_design_summary, py::arg("study"), py::arg("run"), py::arg("out_dir"),
        "Writes out_dir/summary.csv and out_dir/summary.json atomically.");
  m.def("design_aggregates", &design_aggregates, py::arg("study"), py::arg("run"),
        "The DesignAggregate of each design (study order) over its jobs in the run.");
  m.def("map_metrics", &map_metrics, py::arg("map"),
        py::arg_v("params", DesignMetricParams{}, "DesignMetricParams()"),
        "The design metrics of a map (docs/design.md).");
  m.def("aggregate_metrics", &aggregate_metrics, py::arg("maps"), py::arg("failed") = 0,
        "The aggregate of a list of MapMetrics (one design over its objects).");
}

}  // namespace graspmap::python
