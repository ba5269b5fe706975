// A design study's batch: job keys (content hashes), the cache in OUT/maps/, and the jobs' run.
#include <chrono>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <utility>

#include "graspmap/atomic_file.hpp"
#include "graspmap/design.hpp"
#include "graspmap/error.hpp"
#include "graspmap/file_hash.hpp"
#include "graspmap/map_io.hpp"
#include "graspmap/object_input.hpp"
#include "io/yaml_fields.hpp"

namespace graspmap {

namespace fs = std::filesystem;
using yaml_fields::format_number;

namespace {

/// Appends "name=value\n" for every field of a table (all but the names in `skip`).
template <class Params>
void add_fields(std::ostringstream& s, const char* group, const std::vector<ParamField<Params>>& table,
                const Params& p, std::string_view skip = {}) {
  for (const ParamField<Params>& f : table)
    if (skip != f.name) s << group << "." << f.name << "=" << format_number(f.get(p)) << "\n";
}

void add_vector(std::ostringstream& s, const char* name, const Eigen::Vector3d& v) {
  s << name << "=" << format_number(v.x()) << "," << format_number(v.y()) << "," << format_number(v.z())
    << "\n";
}

/// Every field of the gripper model, in a fixed order: the map depends on these only.
void add_gripper(std::ostringstream& s, const GripperModel& g) {
  s << "gripper.name=" << g.name << "\ngripper.kind=" << g.kind
    << "\ngripper.closing=" << (g.closing == Closing::Symmetric ? "symmetric" : "independent") << "\n";
  add_vector(s, "gripper.palm.center", g.palm.center);
  add_vector(s, "gripper.palm.size", g.palm.size);
  s << "gripper.tcp_offset=" << format_number(g.tcp_offset) << "\n";
  s << "gripper.force=" << (g.force ? format_number(*g.force) : "none") << "\n";
  s << "gripper.close_speed=" << (g.close_speed ? format_number(*g.close_speed) : "none") << "\n";
  for (const Finger& f : g.fingers) {
    add_vector(s, "finger.pad_center", f.pad_center);
    add_vector(s, "finger.closing", f.closing);
    for (const double v : {f.travel, f.pad_width, f.pad_height, f.pad_thickness, f.length, f.link_width})
      s << "finger=" << format_number(v) << "\n";
  }
}

ObjectInputParams object_input(const DesignStudy& study, const DesignObject& object) {
  ObjectInputParams p;
  p.sampling = study.sampling;
  p.support = object.support;
  return p;
}

MapParams job_map_params(const DesignStudy& study, const DesignObject& object, int threads) {
  MapParams p = study.map;
  if (object.mass) p.measures.object_mass = *object.mass;
  if (threads >= 0) p.threads = threads;
  return p;
}

/// The map at `path` when it reads back as this job's map (same gripper and object file).
std::unique_ptr<GraspMap> cached_map(const std::string& path, const DesignVariant& design,
                                     const DesignObject& object) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return nullptr;
  try {
    auto map = std::make_unique<GraspMap>(read_map(path));
    if (map->gripper_name == design.gripper.name && map->input_hash == object.file_hash) return map;
  } catch (const Error&) {  // unreadable, partial or not a map: computed again
  }
  return nullptr;
}

/// The object model of the jobs of one object, prepared at its first computed job (or the error).
struct PreparedObject {
  std::size_t index = std::size_t(-1);
  std::unique_ptr<ObjectModel> model;
  std::string error;
};

}  // namespace

std::string design_job_key(const DesignStudy& study, std::size_t design, std::size_t object) {
  const DesignObject& o = study.objects.at(object);
  const MapParams p = job_map_params(study, o, -1);
  std::ostringstream s;
  s << "graspmap design job\nmap_format_version=" << kMapFormatVersion << "\n";
  add_gripper(s, study.designs.at(design).gripper);
  s << "object.hash=" << o.file_hash << "\nobject.support=" << int(o.support.mode) << "\n";
  add_vector(s, "object.support.up", o.support.up);
  s << "object.support.height=" << format_number(o.support.height) << "\n";
  for (int i = 0; i < 4; ++i) s << "object.support.plane=" << format_number(o.support.plane[i]) << "\n";
  s << "sampling.points=" << study.sampling.point_count
    << "\nsampling.spacing=" << format_number(study.sampling.spacing)
    << "\nmap.method=" << to_string(p.method) << "\n";
  add_fields(s, "map", map_param_fields(), p, "threads");
  add_fields(s, "simulation", simulation_param_fields(), p.simulation);
  add_fields(s, "measures", measure_param_fields(), p.measures);
  add_fields(s, "surface", surface_scan_param_fields(), p.surface);
  add_fields(s, "acceptance", acceptance_param_fields(), p.acceptance);
  s << "flags=" << p.measures.wrench << p.measures.volume << p.measures.linf << p.acceptance.friction_cone
    << p.acceptance.single_view << p.observation.enabled << "\n";
  for (const double w : p.weights.weights) s << "weight=" << format_number(w) << "\n";
  return hex16(fnv1a64(s.str()));
}

std::vector<DesignJob> design_jobs(const DesignStudy& study) {
  std::vector<DesignJob> jobs;
  for (std::size_t o = 0; o < study.objects.size(); ++o)
    for (std::size_t d = 0; d < study.designs.size(); ++d) {
      DesignJob j{d, o, design_job_key(study, d, o), {}};
      j.map_file = "maps/" + j.key + ".h5";
      jobs.push_back(std::move(j));
    }
  return jobs;
}

DesignRun run_design(const DesignStudy& study, const std::string& out_dir, const DesignRunOptions& options) {
  if (options.ranks < 1 || options.rank < 0 || options.rank >= options.ranks)
    throw Error("DesignRunOptions::rank: must be within [0, ranks), got rank " +
                std::to_string(options.rank) + " of " + std::to_string(options.ranks));
  std::error_code ec;
  fs::create_directories(fs::path(out_dir) / "maps", ec);
  if (ec) throw Error(out_dir + ": cannot create the folder 'maps': " + ec.message());
  check_output_path((fs::path(out_dir) / "maps" / "probe.h5").string());
  for (const DesignObject& o : study.objects) protect_input(o.path);

  const std::vector<DesignJob> all = design_jobs(study);
  auto next = std::size_t(options.rank);  // the static split's next job
  const auto next_job = [&]() -> std::optional<std::size_t> {
    if (options.next_job) {
      const std::optional<std::size_t> i = options.next_job();
      if (i && *i >= all.size())
        throw Error("DesignRunOptions::next_job: job " + std::to_string(*i) + " of " +
                    std::to_string(all.size()));
      return i;
    }
    if (next >= all.size()) return std::nullopt;
    return std::exchange(next, next + std::size_t(options.ranks));
  };

  DesignRun run;
  const auto ranks = std::size_t(options.ranks);
  const auto total = std::int64_t(options.next_job ? all.size() : (all.size() + ranks - 1 - next) / ranks);
  if (options.progress && !options.progress(ProgressStage::Batch, 0, total))
    throw Cancelled("design maps cancelled");
  PreparedObject prepared;
  while (const std::optional<std::size_t> index = next_job()) {
    const DesignJob& job = all[*index];
    const auto start = std::chrono::steady_clock::now();
    const DesignVariant& design = study.designs[job.design];
    const DesignObject& object = study.objects[job.object];
    const std::string path = (fs::path(out_dir) / job.map_file).string();
    DesignJobResult r;
    r.job = job;
    try {
      std::unique_ptr<GraspMap> map = cached_map(path, design, object);
      r.status = DesignJobResult::Status::Reused;
      if (!map) {
        if (prepared.index != job.object) {  // each object once, for all its designs
          prepared = PreparedObject{job.object, nullptr, {}};
          try {
            const WarningFn warn = [&](const std::string& w) {
              if (options.warning) options.warning(object.name + ": " + w);
            };
            prepared.model = std::make_unique<ObjectModel>(
                load_object(object.path, object_input(study, object), {}, warn));
          } catch (const Cancelled&) {
            throw;
          } catch (const std::exception& e) {
            prepared.error = e.what();
          }
        }
        if (!prepared.model) throw Error(prepared.error);
        map = std::make_unique<GraspMap>(
            build_map(*prepared.model, design.gripper, job_map_params(study, object, options.threads)));
        map->input_file = object.path;
        map->input_hash = object.file_hash;
        write_map(*map, path);
        r.status = DesignJobResult::Status::Computed;
      }
      r.metrics = map_metrics(*map, study.metrics);
    } catch (const Cancelled&) {
      throw;
    } catch (const std::exception& e) {
      r.status = DesignJobResult::Status::Failed;
      r.error = e.what();
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    run.computed += r.status == DesignJobResult::Status::Computed;
    run.reused += r.status == DesignJobResult::Status::Reused;
    run.failed += r.status == DesignJobResult::Status::Failed;
    run.jobs.push_back(std::move(r));
    if (options.progress && !options.progress(ProgressStage::Batch, std::int64_t(run.jobs.size()), total))
      throw Cancelled("design maps cancelled");
  }
  return run;
}

}  // namespace graspmap
