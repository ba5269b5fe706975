// The report pages (docs/viewer.md, docs/design.md "Report"): a map's 3D view page and a design
// study's report.html. They read HDF5 maps, so they keep the GIL (as read_map does).
#include "common.hpp"
#include "graspmap/design_report.hpp"
#include "graspmap/map_view.hpp"

namespace graspmap::python {

void bind_report(py::module_& m) {
  m.def("viewer_available", &viewer_available,
        "Whether this build embeds the 3D viewer (three.js, bundled from web/ at build time).");
  m.def(
      "write_map_view",
      [](const std::string& map_path, const std::string& html_path, int top, const std::string& cloud,
         std::size_t max_points) {
        MapViewOptions o;
        o.top = top;
        o.cloud = cloud;
        o.max_points = max_points;
        const MapViewResult r = write_map_view(map_path, html_path, o);
        py::dict out;
        out["cloud"] = r.cloud;
        out["points"] = r.points;
        out["grasps"] = r.grasps;
        return out;
      },
      py::arg("map_path"), py::arg("html_path"), py::arg("top") = 50, py::arg("cloud") = "",
      py::arg("max_points") = 4000,
      "Writes the self-contained 3D view page of the map file at map_path (as `graspmap view`): the\n"
      "object's points (from `cloud`, default the file the map names), the `top` best grasps as\n"
      "gripper outlines coloured by grade, the support plane. Returns {'cloud', 'points', 'grasps'}.\n"
      "Raises graspmap.Error naming the file, or when the build has no viewer (viewer_available()).");
  m.def(
      "write_design_report",
      [](const std::string& out_dir, int top, std::size_t max_points) {
        DesignReportOptions o;
        o.top = top;
        o.max_points = max_points;
        write_design_report(out_dir, o);
      },
      py::arg("out_dir"), py::arg("top") = 20, py::arg("max_points") = 2000,
      "Writes out_dir/report.html from out_dir/summary.json and its maps (as `graspmap design`\n"
      "does): summary table, bar charts, small multiples, Pareto view, 3D view (without one, a\n"
      "note, when the build has no viewer).");
}

}  // namespace graspmap::python
