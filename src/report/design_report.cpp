// OUT/report.html of a design study (design_report.hpp): read from summary.json and the maps.
#include "graspmap/design_report.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include "graspmap/atomic_file.hpp"
#include "graspmap/error.hpp"
#include "graspmap/grasp_formats.hpp"
#include "graspmap/html.hpp"
#include "graspmap/input_file.hpp"
#include "graspmap/map_io.hpp"
#include "graspmap/map_view.hpp"
#include "report/html_page.hpp"
#include "report/svg_charts.hpp"
#include "report/view_data.hpp"

namespace graspmap {

namespace fs = std::filesystem;
using report::json;
/// summary.json in its own key order (the metrics appear as the summary lists them).
using ordered = nlohmann::ordered_json;

namespace {

/// The keys of `entries[*][member]` (or of the entries themselves when member is empty) whose
/// values are numbers or null, in order of first appearance; `skip` left out.
std::vector<std::string> number_keys(const ordered& entries, const std::string& member,
                                     const std::vector<std::string>& skip) {
  std::vector<std::string> keys;
  for (const ordered& e : entries) {
    const ordered& o = member.empty() ? e : e.value(member, ordered::object());
    if (!o.is_object()) continue;
    for (const auto& [key, value] : o.items())
      if ((value.is_number() || value.is_boolean()) &&
          std::find(keys.begin(), keys.end(), key) == keys.end() &&
          std::find(skip.begin(), skip.end(), key) == skip.end())
        keys.push_back(key);
  }
  return keys;
}

double number_of(const ordered& o, const std::string& key) {
  if (!o.is_object() || !o.contains(key)) return std::nan("");
  const ordered& v = o.at(key);
  if (v.is_boolean()) return v.get<bool>() ? 1 : 0;
  return v.is_number() ? v.get<double>() : std::nan("");
}

std::string cell_text(double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : "–"; }

/// One (design, object) map that read back.
struct ReadMap {
  std::size_t design = 0;
  std::string object, path;
  GraspMap map;
};

struct Study {
  ordered summary;
  std::vector<std::string> designs, objects;
  std::vector<ReadMap> maps;                ///< the maps of ok jobs that read back
  std::vector<std::optional<double>> span;  ///< per design: the gripper's open span (m)
  std::vector<std::optional<GripperModel>> grippers;
};

Study load_study(const std::string& out_dir, const DesignReportOptions& options) {
  const std::string path = (fs::path(out_dir) / "summary.json").string();
  Study s;
  try {
    s.summary = ordered::parse(read_input_file(path));
  } catch (const json::exception& e) {
    throw Error(path + ": not JSON: " + e.what());
  }
  if (!s.summary.is_object() || s.summary.value("format", "") != "graspmap-design-summary" ||
      !s.summary.contains("designs") || !s.summary["designs"].is_array())
    throw Error(path + ": not a design summary (format 'graspmap-design-summary' with a 'designs' list)");
  for (const ordered& d : s.summary["designs"]) {
    s.designs.push_back(d.value("name", "?"));
    s.span.emplace_back();
    s.grippers.emplace_back();
    for (const ordered& o : d.value("objects", ordered::array())) {
      const std::string object = o.value("object", "?");
      if (std::find(s.objects.begin(), s.objects.end(), object) == s.objects.end())
        s.objects.push_back(object);
      if (o.value("status", "failed") == "failed" || !o.contains("map")) continue;
      const std::string map_path = (fs::path(out_dir) / o.value("map", "")).string();
      try {
        ReadMap m{s.designs.size() - 1, object, map_path, read_map(map_path)};
        if (!s.grippers.back()) {
          s.grippers.back() = report::map_gripper(m.map, map_path);
          s.span.back() = open_width(*s.grippers.back());
        }
        s.maps.push_back(std::move(m));
      } catch (const Error& e) {
        if (options.warning) options.warning(std::string("report: ") + e.what());
      }
    }
  }
  return s;
}

std::string summary_table(const Study& s, const std::vector<std::string>& metrics) {
  const std::vector<std::string> swept = number_keys(s.summary["designs"], "swept", {});
  std::string h = "<table id=\"summary\"><tr><th class=\"l\">design</th>";
  for (const std::string& k : swept) h += "<th>" + html_escape(k) + "</th>";
  for (const std::string& k : metrics) h += "<th>" + html_escape(k) + "</th>";
  h += "</tr>\n";
  for (const ordered& d : s.summary["designs"]) {
    h += "<tr><td class=\"l\">" + html_escape(d.value("name", "?")) + "</td>";
    for (const std::string& k : swept)
      h += "<td>" + cell_text(number_of(d.value("swept", ordered::object()), k)) + "</td>";
    for (const std::string& k : metrics)
      h += "<td>" + cell_text(number_of(d.value("aggregate", ordered::object()), k)) + "</td>";
    h += "</tr>\n";
  }
  return h + "</table>\n";
}

std::string metric_bars(const Study& s, const std::vector<std::string>& metrics) {
  std::string h;
  for (const std::string& k : metrics) {
    if (k == "objects" || k == "objects_failed") continue;  // counts, in the table
    std::vector<report::Bar> bars;
    std::size_t i = 0;
    for (const ordered& d : s.summary["designs"])
      bars.push_back({d.value("name", "?"), number_of(d.value("aggregate", ordered::object()), k),
                      report::series_color(i++)});
    h += "<div class=\"chart\" data-metric=\"" + html_escape(k) + "\">" + report::bar_chart_svg(k, bars) +
         "</div>\n";
  }
  return h;
}

std::string legend(const Study& s) {
  std::string h = "<p class=\"legend\">";
  for (std::size_t i = 0; i < s.designs.size(); ++i)
    h += "<span><i style=\"background:" + report::series_color(i) + "\"></i>" + html_escape(s.designs[i]) +
         "</span>";
  return h + "</p>\n";
}

std::string small_multiples(const Study& s) {
  const ordered& designs = s.summary["designs"];
  ordered entries = ordered::array();
  for (const ordered& d : designs)
    for (const ordered& o : d.value("objects", ordered::array())) entries.push_back(o);
  std::string h = legend(s);
  for (const std::string& k : number_keys(entries, "", {"seconds"})) {
    // values[object][design]; one scale per metric so that the panels compare.
    std::vector<std::vector<report::Bar>> panels(s.objects.size());
    double top = 0;
    std::size_t di = 0;
    for (const ordered& d : designs) {
      for (std::size_t oi = 0; oi < s.objects.size(); ++oi) {
        double v = std::nan("");
        for (const ordered& o : d.value("objects", ordered::array()))
          if (o.value("object", "") == s.objects[oi]) v = number_of(o, k);
        if (std::isfinite(v)) top = std::max(top, v);
        panels[oi].push_back({s.designs[di], v, report::series_color(di)});
      }
      ++di;
    }
    h +=
        "<h3>" + html_escape(k) + "</h3>\n<div class=\"multiples\" data-metric=\"" + html_escape(k) + "\">\n";
    for (std::size_t oi = 0; oi < s.objects.size(); ++oi)
      h += report::small_bars_svg(s.objects[oi], panels[oi], top);
    h += "</div>\n";
  }
  return h;
}

std::string pareto_views(const Study& s, const std::vector<std::string>& metrics) {
  std::string h;
  for (const std::string& k : metrics) {
    if (k.find("coverage") == std::string::npos && k.find("success") == std::string::npos) continue;
    std::vector<report::ParetoPoint> points;
    std::size_t i = 0;
    for (const ordered& d : s.summary["designs"]) {
      const double span = s.span[i] ? *s.span[i] * 1000 : std::nan("");
      points.push_back({s.designs[i++], span, number_of(d.value("aggregate", ordered::object()), k)});
    }
    h += "<div class=\"chart pareto\" data-metric=\"" + html_escape(k) + "\">" +
         report::pareto_svg(k + " vs opening", "open span: largest distance between open pads (mm)", k,
                            points) +
         "</div>\n";
  }
  return h.empty() ? "<p>No coverage metric in the summary.</p>\n" : h;
}

std::string failures(const Study& s) {
  std::string h;
  for (const ordered& d : s.summary["designs"])
    for (const ordered& o : d.value("objects", ordered::array()))
      if (o.value("status", "") == "failed")
        h += "<li>" + html_escape(d.value("name", "?")) + " on " + html_escape(o.value("object", "?")) +
             ": " + html_escape(o.value("error", "")) + "</li>\n";
  return h.empty() ? "" : "<h2>Failed jobs</h2>\n<ul class=\"failed\">\n" + h + "</ul>\n";
}

json view_data(const Study& s, const DesignReportOptions& options) {
  json clouds = json::array(), grippers = json::array(), scenes = json::array();
  std::vector<int> cloud_of(s.objects.size(), -2), gripper_of(s.designs.size(), -1);  // -2: not tried
  for (const ReadMap& m : s.maps) {
    const std::size_t oi =
        std::size_t(std::find(s.objects.begin(), s.objects.end(), m.object) - s.objects.begin());
    if (cloud_of[oi] == -2) {
      cloud_of[oi] = -1;
      MapViewOptions view;
      view.max_points = options.max_points;
      try {
        clouds.push_back(report::cloud_json(map_object_points(m.map, m.path, view), m.map.support));
        cloud_of[oi] = int(clouds.size()) - 1;
      } catch (const Error& e) {
        if (options.warning) options.warning(std::string("report: 3D view of ") + m.object + ": " + e.what());
      }
    }
    if (cloud_of[oi] < 0) continue;
    if (gripper_of[m.design] < 0 && s.grippers[m.design]) {
      grippers.push_back(report::gripper_json(*s.grippers[m.design]));
      gripper_of[m.design] = int(grippers.size()) - 1;
    }
    const json grasps = report::grasps_json(m.map, options.top);
    scenes.push_back(
        {{"design", s.designs[m.design]},
         {"object", m.object},
         {"cloud", cloud_of[oi]},
         {"gripper", gripper_of[m.design]},
         {"grasps", grasps},
         {"caption", fmt::format("{} on {}: the {} best of {} cells, coloured by grade; object frame (m)",
                                 s.designs[m.design], m.object, grasps.size(), m.map.cells.size())}});
  }
  return {{"clouds", clouds}, {"grippers", grippers}, {"scenes", scenes}};
}

}  // namespace

std::string design_report_html(const std::string& out_dir, const DesignReportOptions& options) {
  const Study s = load_study(out_dir, options);
  const std::vector<std::string> metrics = number_keys(s.summary["designs"], "aggregate", {});
  const ordered& jobs = s.summary.value("jobs", ordered::object());
  std::string h = report::page_start("graspmap design: " + s.summary.value("design_file", ""));
  h += "<h1>Gripper design study: " + html_escape(s.summary.value("design_file", "")) + "</h1>\n";
  h += fmt::format(
      "<p>{} designs × {} objects; jobs: {} computed, {} reused, {} failed. graspmap {}. "
      "Metrics: docs/design.md; settings: <code>{}</code>.</p>\n",
      s.designs.size(), s.objects.size(), number_of(jobs, "computed"), number_of(jobs, "reused"),
      number_of(jobs, "failed"), html_escape(s.summary.value("graspmap_version", "?")),
      html_escape(s.summary.value("metrics", ordered::object()).dump()));
  h += "<h2>Summary</h2>\n<div style=\"overflow-x:auto\">" + summary_table(s, metrics) + "</div>\n";
  h += "<h2>Metrics by design</h2>\n" + metric_bars(s, metrics);
  h += "<h2>Per object</h2>\n" + small_multiples(s);
  h += "<h2>Pareto view</h2>\n<p>Each design's metric against its gripper's opening (smaller fits more "
       "clutter); filled: non-dominated (no other design is as small and as good, and better in one).</p>\n" +
       pareto_views(s, metrics);
  h += failures(s);
  h += "<h2>3D view</h2>\n<p>The object's points and each map's best grasps as gripper outlines (palm, pads "
       "and links, fingers closed to their contacts), coloured by grade.</p>\n";
  h += report::viewer_section(view_data(s, options));
  return h + report::page_end();
}

void write_design_report(const std::string& out_dir, const DesignReportOptions& options) {
  write_file_atomically((fs::path(out_dir) / "report.html").string(), design_report_html(out_dir, options));
}

}  // namespace graspmap
