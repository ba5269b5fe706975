// Output files of `graspmap validate`: trials.csv, trials.json, summary.json, report.html and
// the trajectory records (docs/validation.md gives every field).
#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "graspmap/atomic_file.hpp"
#include "graspmap/error.hpp"
#include "graspmap/html.hpp"
#include "json_output.hpp"
#include "validation_report.hpp"

namespace graspmap::cli {

using nlohmann::json;

namespace {

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json opt(const std::optional<double>& v) { return v ? num(*v) : json(nullptr); }

// Shortest round-trip text of a double; empty for NaN/inf (CSV).
std::string csv_num(double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string(); }

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return out + "\"";
}

json pose_json(const Eigen::Isometry3d& pose) {
  return frame_json(pose.translation(), Eigen::Quaterniond(pose.linear()));
}

json rate_json(const RateStats& s) {
  return {{"trials", s.trials},
          {"feasible", s.feasible},
          {"successes", s.successes},
          {"success_rate", opt(s.rate())},
          {"success_rate_feasible", opt(s.feasible_rate())}};
}

// Every field of the PhysicsParams table, under its name, with its own type (int or double).
json physics_json(const PhysicsParams& p) {
  json j = json::object();
  for (const ParamField<PhysicsParams>& f : physics_param_fields())
    std::visit([&](auto member) { j[f.name] = p.*member; }, f.member);
  return j;
}

std::string fmt_opt(const std::optional<double>& v, int digits = 3) {
  return v ? fmt::format("{:.{}f}", *v, digits) : std::string("n/a");
}

std::string trials_csv(const ValidationRun& run) {
  std::string out = "trial,cell_id,source,decile,pos_x,pos_y,pos_z,quat_w,quat_x,quat_y,quat_z";
  for (const auto& name : measure_names()) out += fmt::format(",{}", name);
  out += ",outcome,detail,slip,pads_in_contact,sim_time\n";
  for (const ValidationTrial& t : run.trials) {
    const Eigen::Vector3d& p = t.cell.position;
    const Eigen::Quaterniond& q = t.cell.rotation;
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{}", t.index, t.cell.cell_id, to_string(t.source),
                       t.decile, csv_num(p.x()), csv_num(p.y()), csv_num(p.z()), csv_num(q.w()),
                       csv_num(q.x()), csv_num(q.y()), csv_num(q.z()));
    for (double v : t.cell.measures) {
      out += ',';
      out += csv_num(v);
    }
    out += fmt::format(",{},{},{},{},{}\n", to_string(t.result.outcome), csv_text(t.result.detail),
                       csv_num(t.result.slip), t.result.pads_in_contact, csv_num(t.result.sim_time));
  }
  return out;
}

// A trial: the grasp tried (the shape of docs/schemas/grasp.schema.json) and what happened.
json trial_json(const GraspMap& map, const ValidationTrial& t) {
  return {{"trial", t.index},
          {"source", to_string(t.source)},
          {"decile", t.decile},
          {"grasp", grasp_json(map, t.cell)},
          {"outcome", to_string(t.result.outcome)},
          {"success", t.result.success()},
          {"detail", t.result.detail},
          {"slip", num(t.result.slip)},
          {"pads_in_contact", t.result.pads_in_contact},
          {"sim_time", num(t.result.sim_time)}};
}

json table_json(const TableInfo& t) {
  json j = {{"used", t.used}, {"note", t.note}, {"normal", nullptr}, {"offset", nullptr}};
  if (t.plane) {
    j["normal"] = {num(t.plane->normal.x()), num(t.plane->normal.y()), num(t.plane->normal.z())};
    j["offset"] = num(t.plane->offset);
    j["settle_shift"] = num(t.settle_shift);
    j["settle_rotation"] = num(t.settle_rotation);
  }
  return j;
}

json summary_json(const GraspMap& map, const ValidationRun& run, const ValidationParams& params,
                  const ValidationInfo& info) {
  const ValidationSummary& s = run.summary;
  json j;
  j["map"] = info.map_file;
  j["object"] = info.object_file;
  j["object_hash"] = info.object_hash;
  j["map_input_hash"] = map.input_hash;
  j["geometry"] = info.geometry;
  j["table"] = table_json(info.table);
  j["gripper"] = info.gripper_name;
  j["map_cells"] = map.cells.size();
  j["trials"] = s.all.trials;
  j["feasible"] = s.all.feasible;
  j["successes"] = s.all.successes;
  j["success_rate"] = opt(s.all.rate());
  j["success_rate_feasible"] = opt(s.all.feasible_rate());
  j["outcomes"] = s.outcomes;
  json auc = json::object();
  for (const MeasureAuc& a : s.auc)
    auc[std::string(measure_names()[a.measure])] = {
        {"auc", opt(a.auc)},
        {"direction", a.higher_is_better ? "higher_is_better" : "lower_is_better"},
        {"successes", a.positives},
        {"failures", a.negatives}};
  j["auc"] = auc;
  j["auc_note"] =
      "ROC AUC of the raw value for predicting success among feasible trials (Mann-Whitney U, ties 1/2); "
      "null when successes or failures are absent. For lower_is_better measures a good predictor has AUC < "
      "0.5.";
  json deciles = json::array();
  for (int d = 0; d < 10; ++d) {
    json e = rate_json(s.deciles[std::size_t(d)]);
    e["decile"] = d;
    e["grade_min"] = d / 10.0;
    e["grade_max"] = (d + 1) / 10.0;
    e["map_cells"] = s.map_cells_per_decile[std::size_t(d)];
    deciles.push_back(e);
  }
  j["deciles"] = deciles;
  j["top10_percent"] = rate_json(s.top10_percent);
  j["top10_percent"]["map_cells"] = s.top10_percent_cells;
  j["top10_percent"]["success_rate_estimate"] = opt(s.top10_success_estimate);
  j["top10_percent"]["feasible_rate_estimate"] = opt(s.top10_feasible_estimate);
  j["top10_percent"]["success_rate_feasible_estimate"] =
      opt(s.top10_success_estimate && s.top10_feasible_estimate && *s.top10_feasible_estimate > 0
              ? std::optional<double>(*s.top10_success_estimate / *s.top10_feasible_estimate)
              : std::nullopt);
  j["top10_sample"] = rate_json(s.top10_sample);
  j["top_k"] = rate_json(s.top_k);
  j["stratified"] = rate_json(s.stratified);
  j["wall_time_s"] = run.wall_time;
  j["trials_per_second"] = run.trials_per_second;
  j["parameters"] = {{"physics", physics_json(params.physics)},
                     {"stratified_trials", params.selection.stratified},
                     {"top_k", params.selection.top_k},
                     {"top10_sample", params.selection.top10_sample},
                     {"seed", params.selection.seed},
                     {"threads", params.threads},
                     {"record_all", params.record_all},
                     {"record_trial", params.record_trial ? json(*params.record_trial) : json(nullptr)},
                     {"record_stride", params.record_stride}};
  j["warnings"] = info.warnings;
  j["quaternion_order"] = "wxyz";
  return j;
}

}  // namespace

std::string table_text(const TableInfo& t) {
  if (!t.used || !t.plane) return "none: " + t.note + " (free-floating trials)";
  const SupportPlane& p = *t.plane;
  return fmt::format(
      "{:.4f} x + {:.4f} y + {:.4f} z + {:.4f} = 0 ({}); the object settled on it by {:.2f} mm, "
      "{:.2f} deg",
      p.normal.x(), p.normal.y(), p.normal.z(), p.offset, t.note, 1000 * t.settle_shift,
      t.settle_rotation * 180 / M_PI);
}

namespace {

// ---- report.html: inline SVG only.

constexpr const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                   "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f",
                                   "#393b79", "#637939", "#8c6d31", "#843c39"};

std::string decile_svg(const ValidationSummary& s) {
  const double W = 640, H = 300, left = 50, right = 10, top = 20, bottom = 50;
  const double pw = W - left - right, ph = H - top - bottom, bw = pw / 10;
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" "
      "font-family=\"sans-serif\" font-size=\"11\">\n",
      W, H, W, H);
  for (int i = 0; i <= 4; ++i) {
    const double y = top + ph * (1 - i / 4.0);
    svg += fmt::format(
        "<line x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>"
        "<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{:.2f}</text>\n",
        left, y, left + pw, y, left - 4, y + 4, i / 4.0);
  }
  for (int d = 0; d < 10; ++d) {
    const RateStats& r = s.deciles[std::size_t(d)];
    const double x = left + d * bw;
    if (r.rate()) {
      const double h = ph * *r.rate();
      svg += fmt::format(
          "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#1f77b4\">"
          "<title>grade [{:.1f},{:.1f}): {} of {} trials succeeded ({} feasible)</title></rect>\n",
          x + 0.1 * bw, top + ph - h, 0.8 * bw, h, d / 10.0, (d + 1) / 10.0, r.successes, r.trials,
          r.feasible);
      if (r.feasible_rate())
        svg += fmt::format(
            "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#d62728\" "
            "stroke-width=\"2\"/>\n",
            x + 0.1 * bw, top + ph * (1 - *r.feasible_rate()), x + 0.9 * bw,
            top + ph * (1 - *r.feasible_rate()));
    }
    svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}/{}</text>\n", x + bw / 2,
                       top + ph - (r.rate() ? ph * *r.rate() : 0) - 4, r.successes, r.trials);
    svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{:.1f}</text>\n", x + bw / 2,
                       top + ph + 14, d / 10.0);
  }
  svg += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#000\"/>\n", left, top + ph,
                     left + pw, top + ph);
  svg += fmt::format(
      "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">grade decile (lower edge); label = "
      "successes/trials; red line = success rate among feasible trials</text>\n",
      left + pw / 2, H - 12);
  svg += "</svg>\n";
  return svg;
}

std::string roc_svg(const ValidationRun& run) {
  const double S = 370, left = 55, top = 15, size = 300;
  std::vector<bool> success;
  std::vector<const ValidationTrial*> feasible;
  for (const ValidationTrial& t : run.trials)
    if (t.result.feasible()) {
      feasible.push_back(&t);
      success.push_back(t.result.success());
    }
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" "
      "font-family=\"sans-serif\" font-size=\"11\">\n",
      S + 330, S + 20, S + 330, S + 20);
  for (int i = 0; i <= 4; ++i) {
    const double f = i / 4.0;
    svg += fmt::format(
        "<line x1=\"{0:.1f}\" y1=\"{1}\" x2=\"{0:.1f}\" y2=\"{2}\" stroke=\"#eee\"/>"
        "<line x1=\"{3}\" y1=\"{4:.1f}\" x2=\"{5}\" y2=\"{4:.1f}\" stroke=\"#eee\"/>"
        "<text x=\"{0:.1f}\" y=\"{6}\" text-anchor=\"middle\">{7:.2f}</text>"
        "<text x=\"{8}\" y=\"{9:.1f}\" text-anchor=\"end\">{7:.2f}</text>\n",
        left + f * size, top, top + size, left, top + size * (1 - f), left + size, top + size + 14, f,
        left - 4, top + size * (1 - f) + 4);
  }
  svg += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#000\"/>\n",
                     left, top, size, size);
  svg += fmt::format(
      "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#999\" stroke-dasharray=\"4 3\"/>\n", left,
      top + size, left + size, top);
  svg += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">false positive rate</text>\n",
                     left + size / 2, top + size + 30);
  svg += fmt::format(
      "<text x=\"12\" y=\"{0}\" text-anchor=\"middle\" transform=\"rotate(-90 12 {0})\">"
      "true positive rate</text>\n",
      top + size / 2);
  int legend = 0;
  for (const MeasureAuc& a : run.summary.auc) {
    if (!a.auc) continue;
    std::vector<double> values;
    values.reserve(feasible.size());
    for (const ValidationTrial* t : feasible) values.push_back(t->cell.measures[a.measure]);
    const std::vector<RocPoint> curve = roc_curve(values, success);
    if (curve.empty()) continue;
    const char* color = kColors[legend % 14];
    std::string points;
    for (const RocPoint& p : curve)
      points += fmt::format("{:.2f},{:.2f} ", left + size * p.false_positive_rate,
                            top + size * (1 - p.true_positive_rate));
    svg += fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" points=\"{}\"/>\n", color,
                       a.measure == kGrade ? 3 : 1.5, points);
    const double ly = top + 10 + 16 * legend;
    svg += fmt::format(
        "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"3\"/>"
        "<text x=\"{}\" y=\"{}\">{} AUC {:.3f}{}</text>\n",
        left + size + 15, ly, left + size + 35, ly, color, left + size + 40, ly + 4,
        measure_names()[a.measure], *a.auc, a.higher_is_better ? "" : " (lower is better)");
    ++legend;
  }
  if (legend == 0)
    svg += fmt::format(
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">no ROC: successes or failures "
        "missing among the feasible trials</text>\n",
        left + size / 2, top + size / 2);
  svg += "</svg>\n";
  return svg;
}

std::string report_html(const GraspMap& map, const ValidationRun& run, const ValidationParams& params,
                        const ValidationInfo& info) {
  const ValidationSummary& s = run.summary;
  std::string h =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>graspmap validate: " +
      html_escape(info.object_file) +
      "</title>\n<style>body{font-family:sans-serif;max-width:980px;margin:1em auto;color:#222}"
      "table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #ccc;padding:2px 8px;"
      "text-align:right}th{background:#f3f3f3}td.l,th.l{text-align:left}.warn{color:#b00}</style>\n"
      "</head><body>\n";
  h += "<h1>Physics validation of a graspability map</h1>\n<table>\n";
  auto row = [&](const std::string& k, const std::string& v) {
    h += "<tr><th class=\"l\">" + html_escape(k) + "</th><td class=\"l\">" + html_escape(v) + "</td></tr>\n";
  };
  row("map", fmt::format("{} ({} cells)", info.map_file, map.cells.size()));
  row("object", info.object_file);
  row("collision geometry", info.geometry);
  row("table", table_text(info.table));
  row("gripper", info.gripper_name);
  row("trials",
      fmt::format("{} ({} stratified by grade decile, {} top-k, {} sampled from the top 10 %), seed {}",
                  s.all.trials, s.stratified.trials, s.top_k.trials, s.top10_sample.trials,
                  params.selection.seed));
  row("feasible", fmt::format("{}", s.all.feasible));
  row("successes", fmt::format("{} (rate {} of all trials, {} of feasible)", s.all.successes,
                               fmt_opt(s.all.rate()), fmt_opt(s.all.feasible_rate())));
  row("ROC AUC of the grade", fmt_opt(s.auc.empty() ? std::nullopt : s.auc[kGrade].auc));
  row("map's top 10% cells",
      fmt::format("{} cells; estimated success rate {} (feasible {}), from {} of {} "
                  "top-k and sampled trials succeeding",
                  s.top10_percent_cells, fmt_opt(s.top10_success_estimate),
                  fmt_opt(s.top10_feasible_estimate), s.top10_percent.successes, s.top10_percent.trials));
  row("top-k cells", fmt::format("{} of {} trials succeeded ({})", s.top_k.successes, s.top_k.trials,
                                 fmt_opt(s.top_k.rate())));
  row("wall time", fmt::format("{:.2f} s ({:.1f} trials/s, {} threads)", run.wall_time, run.trials_per_second,
                               params.threads == 0 ? std::string("all") : std::to_string(params.threads)));
  h += "</table>\n";
  for (const std::string& w : info.warnings) h += "<p class=\"warn\">warning: " + html_escape(w) + "</p>\n";

  h += "<h2>Success rate by grade decile</h2>\n" + decile_svg(s);
  h += "<table><tr><th>grade</th><th>map cells</th><th>trials</th><th>feasible</th><th>successes</th>"
       "<th>success rate</th><th>among feasible</th></tr>\n";
  for (int d = 0; d < 10; ++d) {
    const RateStats& r = s.deciles[std::size_t(d)];
    h += fmt::format(
        "<tr><td>[{:.1f}, "
        "{:.1f}{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
        d / 10.0, (d + 1) / 10.0, d == 9 ? "]" : ")", s.map_cells_per_decile[std::size_t(d)], r.trials,
        r.feasible, r.successes, fmt_opt(r.rate()), fmt_opt(r.feasible_rate()));
  }
  h += "</table>\n<h2>ROC curves (feasible trials, success = positive)</h2>\n" + roc_svg(run);
  h += "<table><tr><th class=\"l\">measure</th><th>AUC</th><th class=\"l\">direction</th><th>successes</th>"
       "<th>failures</th></tr>\n";
  for (const MeasureAuc& a : s.auc)
    h += fmt::format(
        "<tr><td class=\"l\">{}</td><td>{}</td><td class=\"l\">{}</td><td>{}</td><td>{}</td></tr>\n",
        measure_names()[a.measure], fmt_opt(a.auc),
        a.higher_is_better ? "higher is better" : "lower is better", a.positives, a.negatives);
  h += "</table>\n<h2>Outcomes</h2>\n<table>\n";
  for (const auto& [name, count] : s.outcomes)
    h += fmt::format("<tr><th class=\"l\">{}</th><td>{}</td></tr>\n", name, count);
  h +=
      "</table>\n<h2>Parameters</h2>\n<pre>" + html_escape(physics_json(params.physics).dump(2)) + "</pre>\n";
  h += "<p>Files: trials.csv, trials.json (every trial; poses in the object frame, quaternions w,x,y,z), "
       "summary.json.</p>\n</body></html>\n";
  return h;
}

}  // namespace

std::string validation_summary_json(const GraspMap& map, const ValidationRun& run,
                                    const ValidationParams& params, const ValidationInfo& info) {
  return summary_json(map, run, params, info).dump(2) + "\n";
}

std::string trial_record_json(const GraspMap& map, const ValidationTrial& trial, const TrialRecord& record) {
  json samples = json::array();
  for (std::size_t i = 0; i < record.time.size(); ++i) {
    json s = {{"t", record.time[i]}};
    if (i < record.phase.size()) s["phase"] = record.phase[i];
    if (i < record.object.size()) s["object"] = pose_json(record.object[i]);
    if (i < record.wrist.size()) s["wrist"] = pose_json(record.wrist[i]);
    if (i < record.pads.size()) {
      json pads = json::array();
      for (const Eigen::Vector3d& p : record.pads[i]) pads.push_back({p.x(), p.y(), p.z()});
      s["pads"] = pads;
    }
    samples.push_back(std::move(s));
  }
  json j = trial_json(map, trial);
  j["frame"] = "object";
  j["quaternion_order"] = "wxyz";
  j["stride"] = record.stride;
  j["samples"] = std::move(samples);
  return j.dump() + "\n";
}

void check_validation_outputs(const std::string& out_dir) {
  for (const char* name : {"trials.csv", "trials.json", "summary.json", "report.html"})
    check_output_path((std::filesystem::path(out_dir) / name).string());
}

void write_validation_outputs(const GraspMap& map, const ValidationRun& run, const ValidationParams& params,
                              const ValidationInfo& info, const std::string& out_dir) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec || !std::filesystem::is_directory(out_dir))
    throw Error(fmt::format("{}: cannot create folder: {}", out_dir, ec ? ec.message() : "not a folder"));
  const std::filesystem::path dir(out_dir);
  write_file_atomically((dir / "trials.csv").string(), trials_csv(run));
  json trials = json::array();
  for (const ValidationTrial& t : run.trials) trials.push_back(trial_json(map, t));
  write_file_atomically(
      (dir / "trials.json").string(),
      json{{"map", info.map_file}, {"quaternion_order", "wxyz"}, {"trials", trials}}.dump(1) + "\n");
  write_file_atomically((dir / "summary.json").string(), validation_summary_json(map, run, params, info));
  write_file_atomically((dir / "report.html").string(), report_html(map, run, params, info));
}

TrialRecordFn trial_record_writer(const GraspMap& map, const std::string& records_dir) {
  std::error_code ec;
  std::filesystem::create_directories(records_dir, ec);
  if (ec) throw Error(fmt::format("{}: cannot create folder: {}", records_dir, ec.message()));
  return [&map, dir = std::filesystem::path(records_dir)](const ValidationTrial& trial,
                                                          const TrialRecord& record) {
    write_file_atomically((dir / fmt::format("trial_{}.json", trial.index)).string(),
                          trial_record_json(map, trial, record));
  };
}

}  // namespace graspmap::cli
