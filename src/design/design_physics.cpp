// The physics success of a design study: validate's trials on a seeded sample of each map's top
// 10 % cells, cached in OUT/physics/ (include/graspmap/design_physics.hpp, docs/design.md).
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "graspmap/atomic_file.hpp"
#include "graspmap/collision_model.hpp"
#include "graspmap/design_physics.hpp"
#include "graspmap/error.hpp"
#include "graspmap/file_hash.hpp"
#include "graspmap/input_file.hpp"
#include "graspmap/map_io.hpp"
#include "graspmap/validation.hpp"
#include "io/yaml_fields.hpp"

namespace graspmap {

namespace fs = std::filesystem;
using yaml_fields::format_number;

namespace {

constexpr const char* kFormat = "graspmap-design-physics";

CollisionModelParams collision_params(const DesignStudy& study, const DesignObject& object) {
  CollisionModelParams c;
  if (object.collision == "convex-hull")
    c.object_hull = true;
  else if (object.collision != "pieces")
    c.hulls = object.collision;
  c.concavity = study.physics.concavity;
  c.piece_depth = study.physics.piece_depth;
  return c;
}

/// The trial settings of a job as used: the study's protocol, the map's friction and mass.
PhysicsParams job_physics(const DesignStudy& study, const GraspMap& map) {
  PhysicsParams p = study.physics.physics;
  use_map_physics(map, p, study.physics.friction_given, study.physics.mass_given);
  return p;
}

std::string physics_file(const DesignStudy& study, const DesignJob& job) {
  return "physics/" + job.key + "-" + design_physics_key(study, job) + ".json";
}

/// The cached result at `path` when it is this job's (format and key match), else none.
std::optional<DesignPhysicsResult> cached_result(const std::string& path, const std::string& key) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  try {
    const nlohmann::json j = nlohmann::json::parse(read_input_file(path));
    if (j.at("format") != kFormat || j.at("key") != key) return std::nullopt;
    DesignPhysicsResult r;
    r.reused = true;
    r.top_cells = j.at("top_cells").get<std::int64_t>();
    r.trials = j.at("trials").get<std::int64_t>();
    r.feasible = j.at("feasible").get<std::int64_t>();
    r.successes = j.at("successes").get<std::int64_t>();
    if (r.trials > 0) r.success_rate = double(r.successes) / double(r.trials);
    return r;
  } catch (const std::exception&) {  // partial or foreign: run again
    return std::nullopt;
  }
}

/// The trials of one job as stored: counts, the settings as used and one entry per trial.
std::string result_json(const std::string& key, const DesignJob& job, const GraspMap& map,
                        const DesignPhysicsResult& r, const PhysicsParams& physics, const TableInfo& table,
                        const std::string& geometry, const ValidationRun* run) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["format_version"] = 1;
  j["key"] = key;
  j["map"] = job.map_file;
  j["gripper"] = map.gripper_name;
  j["object_hash"] = map.input_hash;
  j["geometry"] = geometry;
  j["table"] = table.note;
  j["top_cells"] = r.top_cells;
  j["trials"] = r.trials;
  j["feasible"] = r.feasible;
  j["successes"] = r.successes;
  j["success_rate"] = r.trials > 0 ? nlohmann::json(r.success_rate) : nlohmann::json(nullptr);
  nlohmann::json params = nlohmann::json::object();
  for (const auto& f : physics_param_fields()) params[f.name] = f.get(physics);
  j["physics"] = params;
  j["quaternion_order"] = "wxyz";
  nlohmann::json trials = nlohmann::json::array();
  if (run)
    for (const ValidationTrial& t : run->trials)
      trials.push_back({{"cell_id", t.cell.cell_id},
                        {"grade", t.cell.measures[kGrade]},
                        {"outcome", to_string(t.result.outcome)},
                        {"detail", t.result.detail}});
  j["trials_list"] = trials;
  return j.dump(1) + "\n";
}

/// The collision model of one object, kept for the designs that follow (jobs go object by object).
struct GeometryCache {
  std::size_t object = std::size_t(-1);
  Eigen::Matrix4d input_from_object = Eigen::Matrix4d::Zero();
  std::shared_ptr<const ObjectGeometry> geometry;

  std::shared_ptr<const ObjectGeometry> get(const DesignStudy& study, std::size_t index,
                                            const GraspMap& map) {
    if (geometry && object == index && input_from_object == map.input_from_object) return geometry;
    const DesignObject& o = study.objects[index];
    geometry = nullptr;
    geometry = std::make_shared<const ObjectGeometry>(
        object_collision_geometry(o.path, map, collision_params(study, o)));
    object = index;
    input_from_object = map.input_from_object;
    return geometry;
  }
};

}  // namespace

std::string design_physics_key(const DesignStudy& study, const DesignJob& job) {
  const DesignPhysicsParams& p = study.physics;
  const DesignObject& object = study.objects.at(job.object);
  std::ostringstream s;
  s << "graspmap design physics\nmap=" << job.key << "\ntrials=" << p.trials << "\nseed=" << p.seed
    << "\ntable=" << p.table << "\n";
  for (const auto& f : physics_param_fields()) {
    const bool from_map = (std::string_view(f.name) == "friction" && !p.friction_given) ||
                          (std::string_view(f.name) == "object_mass" && !p.mass_given);
    s << "physics." << f.name << "=" << (from_map ? std::string("map") : format_number(f.get(p.physics)))
      << "\n";
  }
  s << "collision="
    << (object.collision == "pieces" || object.collision == "convex-hull" ? object.collision : "hulls")
    << "\nconcavity=" << format_number(p.concavity) << "\npiece_depth=" << format_number(p.piece_depth)
    << "\n";
  if (object.collision != "pieces" && object.collision != "convex-hull") {
    std::vector<fs::path> files;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(object.collision, ec)) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files)
      if (fs::is_regular_file(f, ec))
        s << "hull=" << f.filename().string() << ":" << file_fnv1a64(f.string()) << "\n";
  }
  return hex16(fnv1a64(s.str()));
}

void run_design_physics(const DesignStudy& study, const std::string& out_dir, DesignRun& run,
                        const DesignRunOptions& options) {
  const DesignPhysicsParams& p = study.physics;
  if (p.trials < 1) return;
  std::error_code ec;
  fs::create_directories(fs::path(out_dir) / "physics", ec);
  if (ec) throw Error(out_dir + ": cannot create the folder 'physics': " + ec.message());
  check_output_path((fs::path(out_dir) / "physics" / "probe.json").string());

  const std::int64_t total = std::int64_t(run.jobs.size()) * p.trials;
  std::int64_t done = 0;
  const auto report = [&](std::int64_t now) {
    if (options.progress && !options.progress(ProgressStage::PhysicsTrials, now, total))
      throw Cancelled("design physics cancelled");
  };
  report(0);
  GeometryCache geometries;
  for (DesignJobResult& r : run.jobs) {
    if (r.status == DesignJobResult::Status::Failed) {
      report(done += p.trials);
      continue;
    }
    const auto start = std::chrono::steady_clock::now();
    const std::string key = design_physics_key(study, r.job);
    DesignPhysicsResult result;
    result.file = physics_file(study, r.job);
    const std::string path = (fs::path(out_dir) / result.file).string();
    if (auto cached = cached_result(path, key)) {
      cached->file = result.file;
      result = *cached;
    } else {
      try {
        const GraspMap map = read_map((fs::path(out_dir) / r.job.map_file).string());
        const PhysicsParams physics = job_physics(study, map);
        TableInfo table;
        table.note = !p.table      ? "table: false"
                     : map.support ? "the map's support plane"
                                   : "the map has no support plane";
        if (p.table && map.support) table.plane = map.support;
        result.top_cells = std::int64_t(top10_percent_cells(map).size());
        std::string geometry_text;
        std::optional<ValidationRun> trials;
        PhysicsParams used = resolve_drive(physics, study.designs[r.job.design].gripper);  // as stored
        if (!map.cells.empty()) {
          const auto geometry = geometries.get(study, r.job.object, map);
          geometry_text = geometry->source;
          const PhysicsTrial trial(*geometry, study.designs[r.job.design].gripper, physics, table.plane);
          used = trial.params();
          ValidationParams vp;
          vp.physics = used;
          vp.selection.stratified = 0;
          vp.selection.top_k = 0;
          vp.selection.top10_sample = p.trials;
          vp.selection.seed = p.seed;
          vp.threads = options.threads >= 0 ? options.threads : study.map.threads;
          const std::int64_t offset = done;
          const ProgressFn progress = [&](ProgressStage, std::int64_t n, std::int64_t) {
            return !options.progress || options.progress(ProgressStage::PhysicsTrials, offset + n, total);
          };
          trials = run_validation(map, physics_trial_factory(trial), vp, {}, progress);
          const RateStats& s = trials->summary.all;
          result.trials = s.trials;
          result.feasible = s.feasible;
          result.successes = s.successes;
          if (s.trials > 0) result.success_rate = double(s.successes) / double(s.trials);
        }
        write_file_atomically(path, result_json(key, r.job, map, result, used, table, geometry_text,
                                                trials ? &*trials : nullptr));
      } catch (const Cancelled&) {
        throw;
      } catch (const std::exception& e) {
        result = DesignPhysicsResult{};
        result.file = physics_file(study, r.job);
        result.error = e.what();
      }
    }
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.physics = std::move(result);
    report(done += p.trials);
  }
}

}  // namespace graspmap
