// Surface vs volume scan on every YCB scan in ../shared/data, on the same grid.
// Usage: surface_vs_volume [--data DIR] [--gripper G] [--resolution R] [--orientations N]
//                          [--points P] [--threads T] [--repeat K] [--volume-repeat K]
//                          [--surface-repeat K] [--only SUBSTRING] [--normal-cone DEG]
//                          [--margin-factor F] [--sample-spacing M] [--json FILE]
// Prints a markdown table: per object, the wall time of each scan (median of K runs), their
// ratio, cells evaluated, recall / grade-weighted recall / top-10 % recall of the volume map's
// graspable cells in the surface map, whether shared cells are bit-identical, and the surface
// scan's grasp evaluations per second per core. --json also writes every figure (with the CPU
// time of each scan, which a loaded machine disturbs less than the wall time) to FILE.
// The runs of one object alternate volume, surface, volume, surface, ... so both scans see the
// same machine load; the ratio is of the two medians.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "bench_util.hpp"
#include "graspmap/error.hpp"
#include "graspmap/gripper.hpp"
#include "graspmap/gripper_io.hpp"
#include "graspmap/map_builder.hpp"
#include "graspmap/object_input.hpp"
#include "graspmap/queries.hpp"

using namespace graspmap;
using nlohmann::json;

namespace {

struct Options {
  std::string data = bench::default_data_dir();
  std::string gripper = bench::default_gripper();
  double resolution = 0.005;
  int orientations = MapParams{}.orientations;
  int points = 5000;
  int threads = 0;
  int volume_repeat = 1, surface_repeat = 1;
  std::string only, json_file;
  SurfaceScanParams surface;
};

struct Timed {
  GraspMap map;
  std::vector<double> wall, cpu;
};

void run_once(const ObjectModel& object, const GripperModel& gripper, const MapParams& params, Timed& out) {
  const double w0 = bench::wall_seconds(), c0 = bench::cpu_seconds();
  out.map = build_map(object, gripper, params);
  out.wall.push_back(bench::wall_seconds() - w0);
  out.cpu.push_back(bench::cpu_seconds() - c0);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  const bool parsed = bench::parse_options(argc, argv, [&](const std::string& a, bench::Args& args) {
    if (a == "--data")
      o.data = args.next();
    else if (a == "--gripper")
      o.gripper = args.next();
    else if (a == "--resolution")
      o.resolution = args.number();
    else if (a == "--orientations")
      o.orientations = args.integer();
    else if (a == "--points")
      o.points = args.integer();
    else if (a == "--threads")
      o.threads = args.integer();
    else if (a == "--repeat")
      o.volume_repeat = o.surface_repeat = std::max(1, args.integer());
    else if (a == "--volume-repeat")
      o.volume_repeat = std::max(1, args.integer());
    else if (a == "--surface-repeat")
      o.surface_repeat = std::max(1, args.integer());
    else if (a == "--only")
      o.only = args.next();
    else if (a == "--normal-cone")
      o.surface.normal_cone = args.number() * M_PI / 180;
    else if (a == "--margin-factor")
      o.surface.margin_factor = args.number();
    else if (a == "--sample-spacing")
      o.surface.sample_spacing = args.number();
    else if (a == "--json")
      o.json_file = args.next();
    else
      return false;
    return true;
  });
  if (!parsed) return 2;
  const bench::fs::path objects = bench::fs::path(o.data) / "objects";
  if (!bench::fs::is_directory(objects)) {
    fmt::print(stderr, "no YCB data at {} (pass --data DIR)\n", objects.string());
    return 1;
  }
  try {
    const GripperModel gripper = load_gripper(o.gripper);
    const int threads = o.threads > 0 ? o.threads : int(std::max(1u, std::thread::hardware_concurrency()));
    fmt::print(
        "surface vs volume scan: gripper {}, resolution {} m, {} orientations, {} points per "
        "object, {} threads, normal cone {:.1f} deg, median of {} volume / {} surface run(s)\n\n",
        gripper.name, o.resolution, o.orientations, o.points, threads, o.surface.normal_cone * 180 / M_PI,
        o.volume_repeat, o.surface_repeat);
    fmt::print(
        "| object | volume s | surface s | time ratio | volume cells eval. | surface cells eval. "
        "| graspable (vol) | recall | weighted recall | top-10% recall | identical | "
        "surface evals/s/core |\n");
    fmt::print("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    double worst_ratio = 0, worst_recall = 1;
    json rows = json::array();
    for (const bench::fs::path& mesh : bench::ycb_meshes(objects)) {
      const std::string name = mesh.parent_path().filename().string();
      if (!o.only.empty() && name.find(o.only) == std::string::npos) continue;
      ObjectInputParams in;
      in.sampling.point_count = o.points;
      const ObjectModel object = load_object(mesh.string(), in);
      MapParams volume_params;
      volume_params.resolution = o.resolution;
      volume_params.orientations = o.orientations;
      volume_params.threads = threads;
      volume_params.surface = o.surface;
      volume_params.method = ScanMethod::Volume;
      MapParams surface_params = volume_params;
      surface_params.method = ScanMethod::Surface;
      Timed volume, surface;
      for (int r = 0; r < std::max(o.volume_repeat, o.surface_repeat); ++r) {
        if (r < o.volume_repeat) run_once(object, gripper, volume_params, volume);
        if (r < o.surface_repeat) run_once(object, gripper, surface_params, surface);
      }
      const double t_volume = bench::median(volume.wall), t_surface = bench::median(surface.wall);
      const double c_volume = bench::median(volume.cpu), c_surface = bench::median(surface.cpu);
      const MapComparison c = compare_maps(surface.map, volume.map);
      const double evals_per_core = double(surface.map.counts.cells_evaluated) / (t_surface * threads);
      worst_ratio = std::max(worst_ratio, t_surface / t_volume);
      worst_recall = std::min(worst_recall, c.weighted_recall);
      const OutcomeCounts& why = surface.map.outcomes;
      fmt::print(stderr,
                 "{}: surface candidates {:.3f} s, evaluation {:.3f} s; CPU s volume {:.2f}, surface {:.3f}, "
                 "ratio {:.4f}; surface outcomes: collision support {} object {}, too few contacts {}, "
                 "support {}, friction cone {}, push {}, friction load {}, graspable {}\n",
                 name, surface.map.timings.at("candidates"), surface.map.timings.at("evaluation"), c_volume,
                 c_surface, c_surface / c_volume, why.collision_support, why.collision_object,
                 why.too_few_contacts, why.rejected_support, why.rejected_friction_cone, why.rejected_push,
                 why.rejected_friction_load, why.graspable);
      fmt::print(
          "| {} | {:.2f} | {:.3f} | {:.4f} | {} | {} | {} | {:.4f} | {:.4f} | {:.4f} | {} | {:.0f} |\n", name,
          t_volume, t_surface, t_surface / t_volume, volume.map.counts.cells_evaluated,
          surface.map.counts.cells_evaluated, volume.map.counts.cells_graspable, c.recall, c.weighted_recall,
          c.top10_recall, c.shared_identical ? "yes" : "NO", evals_per_core);
      std::fflush(stdout);
      rows.push_back({{"object", name},
                      {"mesh", mesh.string()},
                      {"object_points", object.size()},
                      {"cells_in_grid", volume.map.counts.cells_in_grid},
                      {"volume",
                       {{"wall_s", volume.wall},
                        {"cpu_s", volume.cpu},
                        {"wall_median_s", t_volume},
                        {"cpu_median_s", c_volume},
                        {"cells_evaluated", volume.map.counts.cells_evaluated},
                        {"cells_collision_free", volume.map.counts.cells_collision_free},
                        {"cells_graspable", volume.map.counts.cells_graspable}}},
                      {"surface",
                       {{"wall_s", surface.wall},
                        {"cpu_s", surface.cpu},
                        {"wall_median_s", t_surface},
                        {"cpu_median_s", c_surface},
                        {"candidates_s", surface.map.timings.at("candidates")},
                        {"evaluation_s", surface.map.timings.at("evaluation")},
                        {"cells_evaluated", surface.map.counts.cells_evaluated},
                        {"cells_collision_free", surface.map.counts.cells_collision_free},
                        {"cells_graspable", surface.map.counts.cells_graspable}}},
                      {"time_ratio", t_surface / t_volume},
                      {"cpu_ratio", c_surface / c_volume},
                      {"cells_ratio", double(surface.map.counts.cells_evaluated) /
                                          double(volume.map.counts.cells_evaluated)},
                      {"recall", c.recall},
                      {"weighted_recall", c.weighted_recall},
                      {"top10_recall", c.top10_recall},
                      {"shared", c.shared},
                      {"shared_identical", c.shared_identical},
                      {"shared_different", c.shared_different},
                      {"surface_evals_per_s_per_core", evals_per_core}});
      if (!o.json_file.empty())  // rewritten after every object: a partial run keeps its rows
        bench::write_json({{"resolution", o.resolution},
                           {"orientations", o.orientations},
                           {"points", o.points},
                           {"threads", threads},
                           {"gripper", gripper.name},
                           {"normal_cone_deg", o.surface.normal_cone * 180 / M_PI},
                           {"volume_repeat", o.volume_repeat},
                           {"surface_repeat", o.surface_repeat},
                           {"objects", rows}},
                          o.json_file);
    }
    fmt::print("\nworst time ratio {:.4f}, worst grade-weighted recall {:.4f}\n", worst_ratio, worst_recall);
  } catch (const Error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
