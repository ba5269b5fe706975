// OUT/summary.csv and OUT/summary.json of a design study (docs/design.md, "Output").
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>

#include "graspmap/atomic_file.hpp"
#include "graspmap/design.hpp"
#include "graspmap/version.hpp"
#include "io/yaml_fields.hpp"

namespace graspmap {

namespace fs = std::filesystem;

namespace {

/// Shortest round-trip text; "" (CSV) or "null" (JSON) for NaN.
std::string number(double v, const char* missing) {
  return std::isfinite(v) ? yaml_fields::format_number(v) : std::string(missing);
}

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string json_text(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20) {
      static const char* kHex = "0123456789abcdef";
      out += std::string("\\u00") + kHex[u >> 4] + kHex[u & 15];
    } else {
      out += c;
    }
  }
  return out + "\"";
}

/// The jobs of each design, in the order of the run.
std::vector<std::vector<const DesignJobResult*>> by_design(const DesignStudy& study, const DesignRun& run) {
  std::vector<std::vector<const DesignJobResult*>> out(study.designs.size());
  for (const DesignJobResult& r : run.jobs) out[r.job.design].push_back(&r);
  return out;
}

/// The physics fields of an aggregate over these jobs (left NaN when none has physics results).
void add_physics(DesignAggregate& a, const std::vector<const DesignJobResult*>& jobs) {
  double all = 0, tried = 0;
  int n_all = 0, n_tried = 0;
  for (const DesignJobResult* r : jobs) {
    if (!r->physics) continue;
    const DesignPhysicsResult& p = *r->physics;
    if (!p.error.empty()) {
      ++a.physics_failed;
      continue;
    }
    a.physics_trials += p.trials;
    a.physics_successes += p.successes;
    const double rate = p.trials > 0 ? p.success_rate : 0.0;
    all += rate;
    ++n_all;
    if (p.trials > 0) {
      tried += rate;
      ++n_tried;
    }
  }
  if (n_all > 0) a.physics_success = all / n_all;
  if (n_tried > 0) a.physics_success_tried = tried / n_tried;
}

DesignAggregate design_aggregate(const std::vector<const DesignJobResult*>& jobs) {
  std::vector<MapMetrics> maps;
  int failed = 0;
  for (const DesignJobResult* r : jobs) {
    if (r->status == DesignJobResult::Status::Failed)
      ++failed;
    else
      maps.push_back(r->metrics);
  }
  DesignAggregate a = aggregate_metrics(maps, failed);
  add_physics(a, jobs);
  return a;
}

/// The metrics of one job as the aggregate over its one object (0 or 1 objects).
DesignAggregate job_aggregate(const DesignJobResult& r) {
  if (r.status == DesignJobResult::Status::Failed) return aggregate_metrics({}, 1);
  DesignAggregate a = aggregate_metrics({r.metrics}, 0);
  add_physics(a, {&r});
  return a;
}

const char* kAggregateColumns =
    "objects,objects_failed,object_coverage,graspable_cells,graspable_share,good_cells,approach_coverage,"
    "pose_tolerance,epsilon_top,physics_trials,physics_successes,physics_success,physics_success_tried";

std::string csv_aggregate(const DesignAggregate& a) {
  std::ostringstream s;
  s << a.objects << "," << a.objects_failed << "," << number(a.object_coverage, "") << ","
    << number(a.graspable_cells, "") << "," << number(a.graspable_share, "") << ","
    << number(a.good_cells, "") << "," << number(a.approach_coverage, "") << ","
    << number(a.pose_tolerance, "") << "," << number(a.epsilon_top, "");
  const bool physics = std::isfinite(a.physics_success) || a.physics_failed > 0;
  s << "," << (physics ? std::to_string(a.physics_trials) : "") << ","
    << (physics ? std::to_string(a.physics_successes) : "") << "," << number(a.physics_success, "") << ","
    << number(a.physics_success_tried, "");
  return s.str();
}

std::string json_aggregate(const DesignAggregate& a) {
  std::ostringstream s;
  s << "{\"objects\": " << a.objects << ", \"objects_failed\": " << a.objects_failed
    << ", \"object_coverage\": " << number(a.object_coverage, "null")
    << ", \"graspable_cells\": " << number(a.graspable_cells, "null")
    << ", \"graspable_share\": " << number(a.graspable_share, "null")
    << ", \"good_cells\": " << number(a.good_cells, "null")
    << ", \"approach_coverage\": " << number(a.approach_coverage, "null")
    << ", \"pose_tolerance\": " << number(a.pose_tolerance, "null")
    << ", \"epsilon_top\": " << number(a.epsilon_top, "null");
  if (std::isfinite(a.physics_success) || a.physics_failed > 0)
    s << ", \"physics_trials\": " << a.physics_trials << ", \"physics_successes\": " << a.physics_successes
      << ", \"physics_failed\": " << a.physics_failed
      << ", \"physics_success\": " << number(a.physics_success, "null")
      << ", \"physics_success_tried\": " << number(a.physics_success_tried, "null");
  s << "}";
  return s.str();
}

/// The job's error, or its trials' ("physics: ...").
std::string job_error(const DesignJobResult& r) {
  if (!r.error.empty() || !r.physics || r.physics->error.empty()) return r.error;
  return "physics: " + r.physics->error;
}

std::string json_physics_settings(const DesignPhysicsParams& p) {
  if (p.trials < 1) return "null";
  std::ostringstream s;
  s << "{\"trials\": " << p.trials << ", \"seed\": " << p.seed
    << ", \"table\": " << (p.table ? "true" : "false") << ", \"top\": \"top 10 % by grade\", \"friction\": "
    << (p.friction_given ? number(p.physics.friction, "null") : std::string("\"map\""))
    << ", \"object_mass\": "
    << (p.mass_given ? number(p.physics.object_mass, "null") : std::string("\"map\"")) << "}";
  return s.str();
}

std::string json_physics_result(const DesignPhysicsResult& p) {
  std::ostringstream s;
  s << "{\"file\": " << json_text(p.file) << ", \"status\": \""
    << (!p.error.empty() ? "failed"
        : p.reused       ? "reused"
                         : "computed")
    << "\", \"top_cells\": " << p.top_cells << ", \"trials\": " << p.trials
    << ", \"feasible\": " << p.feasible << ", \"successes\": " << p.successes
    << ", \"success_rate\": " << number(p.success_rate, "null")
    << ", \"seconds\": " << number(p.seconds, "null");
  if (!p.error.empty()) s << ", \"error\": " << json_text(p.error);
  s << "}";
  return s.str();
}

std::string csv_summary(const DesignStudy& study, const DesignRun& run) {
  std::set<std::string> swept;
  for (const DesignVariant& d : study.designs)
    for (const auto& [key, value] : d.swept) swept.insert(key);
  std::ostringstream s;
  s << "scope,design,object,status";
  for (const std::string& key : swept) s << "," << csv_text(key);
  s << "," << kAggregateColumns << ",cells_collision_free,best_grade,map,seconds,error,physics_file\n";
  const auto row_start = [&](const char* scope, const DesignVariant& d, const std::string& object,
                             const std::string& status) {
    s << scope << "," << csv_text(d.name) << "," << csv_text(object) << "," << status;
    for (const std::string& key : swept) {
      const auto it = d.swept.find(key);
      s << "," << (it == d.swept.end() ? std::string() : number(it->second, ""));
    }
    s << ",";
  };
  const auto jobs = by_design(study, run);
  for (std::size_t d = 0; d < study.designs.size(); ++d) {
    for (const DesignJobResult* r : jobs[d]) {
      const bool ok = r->status != DesignJobResult::Status::Failed;
      row_start("object", study.designs[d], study.objects[r->job.object].name, to_string(r->status));
      s << csv_aggregate(job_aggregate(*r)) << ","
        << (ok ? std::to_string(r->metrics.cells_collision_free) : std::string()) << ","
        << (ok ? number(r->metrics.best_grade, "") : std::string()) << "," << r->job.map_file << ","
        << number(r->seconds, "") << "," << csv_text(job_error(*r)) << ","
        << (r->physics ? r->physics->file : std::string()) << "\n";
    }
    row_start("design", study.designs[d], "", "");
    s << csv_aggregate(design_aggregate(jobs[d])) << ",,,,,,\n";
  }
  return s.str();
}

std::string json_summary(const DesignStudy& study, const DesignRun& run) {
  const DesignMetricParams& m = study.metrics;
  std::ostringstream s;
  s << "{\n  \"format\": \"graspmap-design-summary\",\n  \"format_version\": 1,\n  \"graspmap_version\": "
    << json_text(version()) << ",\n  \"design_file\": " << json_text(study.source)
    << ",\n  \"metrics\": {\"grade\": " << number(m.grade, "null") << ", \"k\": " << m.k
    << ", \"top\": " << m.top << ", \"approach_bands\": " << m.approach_bands
    << ", \"approach_sectors\": " << m.approach_sectors
    << ", \"orientation_neighbours\": " << m.orientation_neighbours
    << "},\n  \"physics\": " << json_physics_settings(study.physics)
    << ",\n  \"jobs\": {\"total\": " << run.jobs.size() << ", \"computed\": " << run.computed
    << ", \"reused\": " << run.reused << ", \"failed\": " << run.failed << "},\n  \"designs\": [";
  const auto jobs = by_design(study, run);
  for (std::size_t d = 0; d < study.designs.size(); ++d) {
    const DesignVariant& v = study.designs[d];
    s << (d ? "," : "") << "\n    {\"name\": " << json_text(v.name)
      << ", \"gripper_file\": " << json_text(v.source) << ", \"swept\": {";
    bool first = true;
    for (const auto& [key, value] : v.swept) {
      s << (first ? "" : ", ") << json_text(key) << ": " << number(value, "null");
      first = false;
    }
    s << "},\n     \"aggregate\": " << json_aggregate(design_aggregate(jobs[d])) << ",\n     \"objects\": [";
    for (std::size_t i = 0; i < jobs[d].size(); ++i) {
      const DesignJobResult& r = *jobs[d][i];
      const MapMetrics& x = r.metrics;
      s << (i ? "," : "") << "\n       {\"object\": " << json_text(study.objects[r.job.object].name)
        << ", \"status\": \"" << to_string(r.status) << "\", \"map\": " << json_text(r.job.map_file)
        << ", \"seconds\": " << number(r.seconds, "null");
      if (r.status == DesignJobResult::Status::Failed) {
        s << ", \"error\": " << json_text(r.error) << "}";
        continue;
      }
      s << ", \"cells_collision_free\": " << x.cells_collision_free
        << ", \"cells_graspable\": " << x.cells_graspable
        << ", \"graspable_share\": " << number(x.graspable_share, "null")
        << ", \"good_cells\": " << x.good_cells << ", \"covered\": " << (x.covered ? "true" : "false")
        << ", \"approach_coverage\": " << number(x.approach_coverage, "null")
        << ", \"pose_tolerance\": " << number(x.pose_tolerance, "null")
        << ", \"epsilon_top\": " << number(x.epsilon_top, "null")
        << ", \"best_grade\": " << number(x.best_grade, "null");
      if (r.physics) s << ", \"physics\": " << json_physics_result(*r.physics);
      s << "}";
    }
    s << "]}";
  }
  s << "\n  ]\n}\n";
  return s.str();
}

}  // namespace

std::vector<DesignAggregate> design_aggregates(const DesignStudy& study, const DesignRun& run) {
  std::vector<DesignAggregate> out;
  for (const auto& jobs : by_design(study, run)) out.push_back(design_aggregate(jobs));
  return out;
}

const char* to_string(DesignJobResult::Status status) {
  switch (status) {
    case DesignJobResult::Status::Computed:
      return "computed";
    case DesignJobResult::Status::Reused:
      return "reused";
    case DesignJobResult::Status::Failed:
      break;
  }
  return "failed";
}

void write_design_summary(const DesignStudy& study, const DesignRun& run, const std::string& out_dir) {
  write_file_atomically((fs::path(out_dir) / "summary.csv").string(), csv_summary(study, run));
  write_file_atomically((fs::path(out_dir) / "summary.json").string(), json_summary(study, run));
}

}  // namespace graspmap
