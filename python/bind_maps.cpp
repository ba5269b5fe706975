// Maps: MapCell, GraspMap with its cells as numpy arrays, HDF5 read/write, and the queries.
#include <algorithm>
#include <string>

#include "common.hpp"
#include "graspmap/map.hpp"
#include "graspmap/map_io.hpp"
#include "graspmap/queries.hpp"

namespace graspmap::python {

namespace {

const MapCell& cell_at(const GraspMap& map, std::int64_t index) {
  const auto n = std::int64_t(map.cells.size());
  if (index < 0) index += n;
  if (index < 0 || index >= n)
    throw py::index_error("cell index out of range (map has " + std::to_string(n) + " cells)");
  return map.cells[std::size_t(index)];
}

/// Column c of an (N, F) array of per-finger values: F = the map's finger count (cells with
/// fewer values leave 0).
template <class Out, class In>
py::array_t<Out> finger_array(const GraspMap& map, std::vector<In> MapCell::*member) {
  std::size_t f = std::size_t(std::max(map.finger_count, 0));
  for (const MapCell& c : map.cells) f = std::max(f, (c.*member).size());
  py::array_t<Out> out({py::ssize_t(map.cells.size()), py::ssize_t(f)});
  auto a = out.template mutable_unchecked<2>();
  for (std::size_t i = 0; i < map.cells.size(); ++i) {
    const std::vector<In>& v = map.cells[i].*member;
    for (std::size_t j = 0; j < f; ++j) a(py::ssize_t(i), py::ssize_t(j)) = j < v.size() ? Out(v[j]) : Out(0);
  }
  return out;
}

py::array_t<std::int64_t> indices_of(const GraspMap& map, const std::vector<const MapCell*>& cells) {
  py::array_t<std::int64_t> out(py::ssize_t(cells.size()));
  auto a = out.mutable_unchecked<1>();
  for (std::size_t i = 0; i < cells.size(); ++i) a(py::ssize_t(i)) = cells[i] - map.cells.data();
  return out;
}

std::vector<MapCell> copies(const std::vector<const MapCell*>& cells) {
  std::vector<MapCell> out;
  out.reserve(cells.size());
  for (const MapCell* c : cells) out.push_back(*c);
  return out;
}

std::string cell_repr(const MapCell& c) {
  return "MapCell(cell_id=" + std::to_string(c.cell_id) +
         ", grade=" + py::repr(py::float_(c.measures[kGrade])).cast<std::string>() + ")";
}

}  // namespace

void bind_maps(py::module_& m) {
  py::class_<MapCell>(
      m, "MapCell",
      "One graspable cell (or an evaluated pose, cell_id -1): the wrist pose in the object frame,\n"
      "every measure, per-finger support and travel, unobserved flags. Read-only copies.")
      .def_readonly("cell_id", &MapCell::cell_id,
                    "voxel_index * orientation_count + orientation; -1 for a free pose")
      .def_property_readonly(
          "position", [](const MapCell& c) { return Eigen::Vector3d(c.position); },
          "wrist origin (palm centre) in the object frame (m), float64 (3,)")
      .def_property_readonly(
          "quaternion", [](const MapCell& c) { return quaternion_to_array(c.rotation); },
          "wrist orientation in the object frame as a unit quaternion in (w, x, y, z) order")
      .def_property_readonly(
          "rotation", [](const MapCell& c) { return Eigen::Matrix3d(c.rotation.toRotationMatrix()); },
          "3x3 rotation: columns = wrist x, y, z axes in the object frame (z = approach)")
      .def_property_readonly(
          "pose", [](const MapCell& c) { return isometry_to_array(object_from_wrist(c)); },
          "4x4 object_from_wrist (same as object_from_wrist(cell))")
      .def_property_readonly(
          "measures", [](const MapCell& c) { return measures_array(c.measures); },
          "float64 (MEASURE_COUNT,) in measure_names() order; NaN = not computed")
      .def_property_readonly("grade", [](const MapCell& c) { return c.measures[kGrade]; })
      .def(
          "measure",
          [](const MapCell& c, const std::string& name) {
            return c.measures[std::size_t(measure_index(name))];
          },
          py::arg("name"), "The measure called `name` (KeyError for an unknown name).")
      .def_property_readonly(
          "finger_support", [](const MapCell& c) { return c.finger_support; },
          "points in each finger's patch (0: no contact), list of int")
      .def_property_readonly(
          "finger_travel", [](const MapCell& c) { return c.finger_travel; },
          "travel used by each finger (m), list of float")
      .def_readonly(
          "unobserved", &MapCell::unobserved,
          "bit i set: finger i closes through space the sensor did not observe (docs/observation.md)")
      .def("__repr__", &cell_repr)
      .def("__copy__", [](const MapCell& c) { return c; })
      .def(
          "__deepcopy__", [](const MapCell& c, const py::dict&) { return c; }, py::arg("memo"));

  py::class_<MapCounts>(m, "MapCounts",
                        "Cells of a map's grid: in the grid, evaluated, collision-free, graspable.")
      .def_readonly("cells_in_grid", &MapCounts::cells_in_grid)
      .def_readonly("cells_evaluated", &MapCounts::cells_evaluated)
      .def_readonly("cells_collision_free", &MapCounts::cells_collision_free)
      .def_readonly("cells_graspable", &MapCounts::cells_graspable)
      .def("__repr__", [](const MapCounts& c) {
        return "MapCounts(cells_in_grid=" + std::to_string(c.cells_in_grid) +
               ", cells_evaluated=" + std::to_string(c.cells_evaluated) +
               ", cells_collision_free=" + std::to_string(c.cells_collision_free) +
               ", cells_graspable=" + std::to_string(c.cells_graspable) + ")";
      });

  py::class_<GraspMap>(
      m, "GraspMap",
      "A graspability map: the graspable cells of a grid (sorted by cell_id) and the metadata.\n"
      "Per-cell data come as numpy arrays with one row per cell, in the same order (each access\n"
      "builds a new array): cell_id (N,) int64, positions (N, 3), quaternions (N, 4) in (w, x, y, z)\n"
      "order, measures (N, MEASURE_COUNT) with columns measure_names(), grades (N,),\n"
      "finger_support (N, F) int32, finger_travel (N, F) float32, unobserved (N,) uint8.\n"
      "Poses are object_from_wrist in the object frame; input_from_object maps them to the input file's "
      "frame.")
      .def("__len__", [](const GraspMap& map) { return map.cells.size(); })
      .def_property_readonly(
          "cell_id",
          [](const GraspMap& map) {
            py::array_t<std::int64_t> out(py::ssize_t(map.cells.size()));
            auto a = out.mutable_unchecked<1>();
            for (std::size_t i = 0; i < map.cells.size(); ++i) a(py::ssize_t(i)) = map.cells[i].cell_id;
            return out;
          },
          "(N,) int64 cell ids, ascending")
      .def_property_readonly(
          "positions",
          [](const GraspMap& map) {
            py::array_t<double> out({py::ssize_t(map.cells.size()), py::ssize_t(3)});
            auto a = out.mutable_unchecked<2>();
            for (std::size_t i = 0; i < map.cells.size(); ++i)
              for (int j = 0; j < 3; ++j) a(py::ssize_t(i), j) = map.cells[i].position[j];
            return out;
          },
          "(N, 3) float64 wrist origins, object frame (m)")
      .def_property_readonly(
          "quaternions",
          [](const GraspMap& map) {
            return quaternions_to_array(
                map.cells.size(), [&](std::size_t i) -> const auto& { return map.cells[i].rotation; });
          },
          "(N, 4) float64 wrist orientations, object frame, in (w, x, y, z) order (scalar first)")
      .def_property_readonly(
          "measures",
          [](const GraspMap& map) {
            py::array_t<double> out({py::ssize_t(map.cells.size()), py::ssize_t(kMeasureCount)});
            auto a = out.mutable_unchecked<2>();
            for (std::size_t i = 0; i < map.cells.size(); ++i)
              for (int j = 0; j < kMeasureCount; ++j)
                a(py::ssize_t(i), j) = map.cells[i].measures[std::size_t(j)];
            return out;
          },
          "(N, MEASURE_COUNT) float64, columns in measure_names() order; NaN = not computed")
      .def_property_readonly(
          "grades",
          [](const GraspMap& map) {
            py::array_t<double> out(py::ssize_t(map.cells.size()));
            auto a = out.mutable_unchecked<1>();
            for (std::size_t i = 0; i < map.cells.size(); ++i)
              a(py::ssize_t(i)) = map.cells[i].measures[kGrade];
            return out;
          },
          "(N,) float64 grades (the 'grade' column of measures)")
      .def_property_readonly(
          "finger_support",
          [](const GraspMap& map) { return finger_array<std::int32_t>(map, &MapCell::finger_support); },
          "(N, F) int32 points in each finger's patch")
      .def_property_readonly(
          "finger_travel",
          [](const GraspMap& map) { return finger_array<float>(map, &MapCell::finger_travel); },
          "(N, F) float32 travel used by each finger (m)")
      .def_property_readonly(
          "unobserved",
          [](const GraspMap& map) {
            py::array_t<std::uint8_t> out(py::ssize_t(map.cells.size()));
            auto a = out.mutable_unchecked<1>();
            for (std::size_t i = 0; i < map.cells.size(); ++i) a(py::ssize_t(i)) = map.cells[i].unobserved;
            return out;
          },
          "(N,) uint8 unobserved flags (bit i: finger i closes through unobserved space)")
      .def(
          "cell", [](const GraspMap& map, std::int64_t i) { return cell_at(map, i); }, py::arg("index"),
          "Cell number `index` (row of the arrays; negative counts from the end) as a MapCell copy.")
      .def(
          "find_cell",
          [](const GraspMap& map, std::int64_t id) -> std::optional<MapCell> {
            const MapCell* c = find_cell(map, id);
            return c ? std::optional<MapCell>(*c) : std::nullopt;
          },
          py::arg("cell_id"), "The cell with this id, or None.")
      .def(
          "index_of",
          [](const GraspMap& map, std::int64_t id) -> std::int64_t {
            const MapCell* c = find_cell(map, id);
            return c ? c - map.cells.data() : -1;
          },
          py::arg("cell_id"), "Row of the cell with this id, or -1.")
      .def_property_readonly(
          "grid", [](const GraspMap& map) { return map.grid; }, "the GridSpec (a copy)")
      .def_property_readonly(
          "counts", [](const GraspMap& map) { return map.counts; }, "MapCounts")
      .def_readonly("method", &GraspMap::method, "ScanMethod")
      .def_readonly("version", &GraspMap::version, "graspmap version that built the map")
      .def_readonly("gripper_name", &GraspMap::gripper_name)
      .def_readonly("gripper_yaml", &GraspMap::gripper_yaml, "the gripper file's text")
      .def_readwrite("input_file", &GraspMap::input_file,
                     "the object file (set it before write_map; '' from build_map)")
      .def_readwrite("input_hash", &GraspMap::input_hash,
                     "file_hash(input_file), 16 hex digits ('' from build_map)")
      .def_property_readonly(
          "input_from_object", [](const GraspMap& map) { return Eigen::Matrix4d(map.input_from_object); },
          "4x4: p_input = T @ [p_object, 1]")
      .def_readonly("object_points", &GraspMap::object_points)
      .def_readonly("object_radius", &GraspMap::object_radius, "rho (m)")
      .def_property_readonly(
          "weights", [](const GraspMap& map) { return map.weights; }, "GradeWeights (a copy)")
      .def_readonly("timings", &GraspMap::timings, "{stage: seconds}")
      .def_readonly("parameters", &GraspMap::parameters, "{name: value} numeric run parameters")
      .def_readonly("finger_count", &GraspMap::finger_count)
      .def_readonly("observation", &GraspMap::observation, "Observation")
      .def_property_readonly(
          "viewpoint", [](const GraspMap& map) { return map.viewpoint; },
          "sensor position in the object frame (single views), or None")
      .def_property_readonly(
          "support", [](const GraspMap& map) { return map.support; },
          "SupportPlane every cell clears (object frame), or None")
      .def("__repr__",
           [](const GraspMap& map) {
             return "GraspMap(" + std::to_string(map.cells.size()) + " cells, " + to_string(map.method) +
                    " scan, gripper " + py::repr(py::str(map.gripper_name)).cast<std::string>() + ")";
           })
      .def("__copy__", [](const GraspMap& map) { return map; })
      .def(
          "__deepcopy__", [](const GraspMap& map, const py::dict&) { return map; }, py::arg("memo"));

  // HDF5 keeps the GIL: Debian's libhdf5 is not thread-safe and h5py may use it in the same process.
  m.def("read_map", &read_map, py::arg("path"),
        "Reads a map file (docs/map-format.md). Raises graspmap.Error naming the file and the problem.");
  m.def(
      "write_map", [](const GraspMap& map, const std::string& path) { write_map(map, path); }, py::arg("map"),
      py::arg("path"),
      "Writes the map atomically (an existing file is left intact on failure). Raises graspmap.Error.");

  // ---- queries
  m.def(
      "best_cells",
      [](const GraspMap& map, int k, bool observed_only) {
        return copies(best_cells(map, k, CellFilter{observed_only}));
      },
      py::arg("map"), py::arg("k"), py::arg("observed_only") = false,
      "The k cells of highest grade as MapCell copies, best first (ties by ascending cell_id, NaN\n"
      "last); observed_only skips cells with any unobserved bit.");
  m.def(
      "best_indices",
      [](const GraspMap& map, int k, bool observed_only) {
        return indices_of(map, best_cells(map, k, CellFilter{observed_only}));
      },
      py::arg("map"), py::arg("k"), py::arg("observed_only") = false,
      "The same as best_cells, as an int64 array of rows into the map's arrays (map.positions[i], ...).");
  m.def(
      "find_cell",
      [](const GraspMap& map, std::int64_t id) -> std::optional<MapCell> {
        const MapCell* c = find_cell(map, id);
        return c ? std::optional<MapCell>(*c) : std::nullopt;
      },
      py::arg("map"), py::arg("cell_id"), "The cell with this id, or None.");

  py::class_<MapSummary>(m, "MapSummary",
                         "summarize(map, top_k): counts, grade histogram and range, top cells, timings.")
      .def_readonly("counts", &MapSummary::counts)
      .def_readonly("cells", &MapSummary::cells, "cells stored in the map")
      .def_readonly("cells_unobserved", &MapSummary::cells_unobserved, "cells with any unobserved bit")
      .def_property_readonly(
          "grade_histogram",
          [](const MapSummary& s) {
            return py::array_t<std::int64_t>(py::ssize_t(s.grade_histogram.size()), s.grade_histogram.data());
          },
          "int64 (10,): bin i counts grades in [i/10, (i+1)/10), the last bin also 1.0")
      .def_readonly("grade_min", &MapSummary::grade_min)
      .def_readonly("grade_max", &MapSummary::grade_max)
      .def_readonly("grade_mean", &MapSummary::grade_mean)
      .def_readonly("top_cells", &MapSummary::top_cells, "best_cells(map, top_k)")
      .def_readonly("timings", &MapSummary::timings, "{stage: seconds}");
  m.def("summarize", &summarize, py::arg("map"), py::arg("top_k") = 5, "A MapSummary of the map.");

  py::class_<MapComparison>(m, "MapComparison",
                            "compare_maps(a, b): A the candidate, B the reference (e.g. a volume map).")
      .def_readonly("same_grid", &MapComparison::same_grid)
      .def_readonly("b_graspable", &MapComparison::b_graspable, "cells in B")
      .def_readonly("a_graspable", &MapComparison::a_graspable, "cells in A")
      .def_readonly("shared", &MapComparison::shared, "cell ids in both")
      .def_readonly("recall", &MapComparison::recall, "shared / b_graspable (NaN when B is empty)")
      .def_readonly("weighted_recall", &MapComparison::weighted_recall,
                    "B's grade over shared cells / over all B cells (NaN when B is empty)")
      .def_readonly("top10_recall", &MapComparison::top10_recall,
                    "fraction of B's top ceil(10%) cells present in A (NaN when B is empty)")
      .def_readonly("shared_identical", &MapComparison::shared_identical,
                    "every shared cell has bit-identical measures, pose, support and travel")
      .def_readonly("shared_different", &MapComparison::shared_different, "shared cells that differ")
      .def("__repr__", [](const MapComparison& c) {
        return "MapComparison(a_graspable=" + std::to_string(c.a_graspable) +
               ", b_graspable=" + std::to_string(c.b_graspable) + ", shared=" + std::to_string(c.shared) +
               ", recall=" + py::repr(py::float_(c.recall)).cast<std::string>() +
               ", shared_identical=" + (c.shared_identical ? "True" : "False") + ")";
      });
  m.def("compare_maps", &compare_maps, py::arg("a"), py::arg("b"),
        "Compares two maps on the same grid cell by cell (B the reference). Raises graspmap.Error\n"
        "for maps on different grids.");

  m.def(
      "object_from_wrist", [](const MapCell& c) { return isometry_to_array(object_from_wrist(c)); },
      py::arg("cell"),
      "The cell's wrist pose in the object frame as a 4x4 matrix [R t; 0 0 0 1] (p_object = R p_wrist + t).");
  m.def(
      "cell_pose_in_input",
      [](const GraspMap& map, const MapCell& c) { return isometry_to_array(cell_pose_in_input(map, c)); },
      py::arg("map"), py::arg("cell"),
      "The cell's wrist pose in the input file's frame as a 4x4 matrix: input_from_object @ "
      "object_from_wrist.");
}

}  // namespace graspmap::python
