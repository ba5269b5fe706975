// Surface vs volume scan on every YCB scan in ../shared/data, on the same grid.
// Usage: surface_vs_volume [--data DIR] [--resolution R] [--orientations N] [--points P]
//                          [--threads T] [--repeat K] [--only SUBSTRING] [--normal-cone DEG]
//                          [--margin-factor F] [--sample-spacing M]
// Prints a markdown table: per object, the wall time of each scan (median of K runs), their
// ratio, cells evaluated, recall / grade-weighted recall / top-10 % recall of the volume map's
// graspable cells in the surface map, whether shared cells are bit-identical, and the surface
// scan's grasp evaluations per second per core.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <chrono>
#include <filesystem>
#include <thread>
#include <string>
#include <vector>

#include "graspmap/error.hpp"
#include "graspmap/gripper.hpp"
#include "graspmap/map_builder.hpp"
#include "graspmap/object_input.hpp"
#include "graspmap/queries.hpp"

namespace fs = std::filesystem;
using namespace graspmap;

namespace {

struct Options {
  std::string data = GRASPMAP_SOURCE_DIR "/../shared/data";
  std::string gripper = GRASPMAP_SOURCE_DIR "/grippers/robotiq-2f85.yaml";
  double resolution = 0.005;
  int orientations = 72;
  int points = 5000;
  int threads = 0;
  int repeat = 1;
  std::string only;
  SurfaceScanParams surface;
};

// One mesh per YCB object folder: the *_visual.obj, else the *_converted.ply.
std::vector<fs::path> ycb_meshes(const fs::path& objects) {
  std::vector<fs::path> out;
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(objects))
    if (e.is_directory() && std::isdigit(static_cast<unsigned char>(e.path().filename().string()[0])))
      dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  for (const auto& d : dirs) {
    fs::path visual, converted;
    for (const auto& f : fs::directory_iterator(d)) {
      const std::string name = f.path().filename().string();
      if (name.ends_with("_visual.obj")) visual = f.path();
      if (name.ends_with("_converted.ply")) converted = f.path();
    }
    if (!visual.empty()) out.push_back(visual);
    else if (!converted.empty()) out.push_back(converted);
  }
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

GraspMap timed_map(const ObjectModel& object, const GripperModel& gripper, const MapParams& params,
                   int repeat, double& seconds) {
  std::vector<double> times;
  GraspMap map;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    map = build_map(object, gripper, params);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  seconds = median(times);
  return map;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw Error("missing value after " + a);
      return argv[++i];
    };
    try {
      if (a == "--data") o.data = next();
      else if (a == "--gripper") o.gripper = next();
      else if (a == "--resolution") o.resolution = std::stod(next());
      else if (a == "--orientations") o.orientations = std::stoi(next());
      else if (a == "--points") o.points = std::stoi(next());
      else if (a == "--threads") o.threads = std::stoi(next());
      else if (a == "--repeat") o.repeat = std::max(1, std::stoi(next()));
      else if (a == "--only") o.only = next();
      else if (a == "--normal-cone") o.surface.normal_cone = std::stod(next()) * M_PI / 180;
      else if (a == "--margin-factor") o.surface.margin_factor = std::stod(next());
      else if (a == "--sample-spacing") o.surface.sample_spacing = std::stod(next());
      else {
        fmt::print(stderr, "unknown option {}\n", a);
        return 2;
      }
    } catch (const std::exception& e) {
      fmt::print(stderr, "bad value for {}: {}\n", a, e.what());
      return 2;
    }
  }
  const fs::path objects = fs::path(o.data) / "objects";
  if (!fs::is_directory(objects)) {
    fmt::print(stderr, "no YCB data at {} (pass --data DIR)\n", objects.string());
    return 1;
  }
  try {
    const GripperModel gripper = load_gripper(o.gripper);
    const int threads = o.threads > 0 ? o.threads : int(std::max(1u, std::thread::hardware_concurrency()));
    fmt::print("surface vs volume scan: gripper {}, resolution {} m, {} orientations, {} points per "
               "object, {} threads, median of {} run(s)\n\n",
               gripper.name, o.resolution, o.orientations, o.points, threads, o.repeat);
    fmt::print("| object | volume s | surface s | time ratio | volume cells eval. | surface cells eval. "
               "| graspable (vol) | recall | weighted recall | top-10% recall | identical | "
               "surface evals/s/core |\n");
    fmt::print("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    double worst_ratio = 0, worst_recall = 1;
    for (const fs::path& mesh : ycb_meshes(objects)) {
      const std::string name = mesh.parent_path().filename().string();
      if (!o.only.empty() && name.find(o.only) == std::string::npos) continue;
      ObjectInputParams in;
      in.sampling.point_count = o.points;
      const ObjectModel object = load_object(mesh.string(), in);
      MapParams params;
      params.resolution = o.resolution;
      params.orientations = o.orientations;
      params.threads = threads;
      params.surface = o.surface;
      double t_volume = 0, t_surface = 0;
      params.method = ScanMethod::Volume;
      const GraspMap volume = timed_map(object, gripper, params, o.repeat, t_volume);
      params.method = ScanMethod::Surface;
      const GraspMap surface = timed_map(object, gripper, params, o.repeat, t_surface);
      const MapComparison c = compare_maps(surface, volume);
      const double evals_per_core =
          double(surface.counts.cells_evaluated) / (t_surface * threads);
      worst_ratio = std::max(worst_ratio, t_surface / t_volume);
      worst_recall = std::min(worst_recall, c.weighted_recall);
      fmt::print(stderr, "{}: surface candidates {:.3f} s, evaluation {:.3f} s\n", name,
                 surface.timings.at("candidates"), surface.timings.at("evaluation"));
      fmt::print("| {} | {:.2f} | {:.3f} | {:.4f} | {} | {} | {} | {:.4f} | {:.4f} | {:.4f} | {} | {:.0f} |\n",
                 name, t_volume, t_surface, t_surface / t_volume, volume.counts.cells_evaluated,
                 surface.counts.cells_evaluated, volume.counts.cells_graspable, c.recall,
                 c.weighted_recall, c.top10_recall, c.shared_identical ? "yes" : "NO", evals_per_core);
      std::fflush(stdout);
    }
    fmt::print("\nworst time ratio {:.4f}, worst grade-weighted recall {:.4f}\n", worst_ratio, worst_recall);
  } catch (const Error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
