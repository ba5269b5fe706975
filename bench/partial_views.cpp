// Partial views, for the study: which cells of a full-model map have their contacts on the
// observed side of one or more simulated views. Re-simulates every cell of the full map on the
// full model (once) and, for each set of view clouds, calls a cell observed-side when every point
// of every finger's contact patch has a point of the set's clouds within --radius (object frame,
// via the map's input_from_object). Writes each set's cell ids (int64, little-endian, ascending)
// to its file and a summary as JSON; scripts/study.py matches them against the partial-view maps
// by cell id.
// Usage: partial_views --mesh MESH --full-map FULL.h5 [--points P] [--gripper G] [--radius R]
//                      [--threads T] [--json OUT.json] --set IDS.bin VIEW.pcd[,VIEW.pcd...] ...
#include <fmt/core.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <thread>
#include <unordered_map>
#include <vector>

#include "bench_util.hpp"
#include "graspmap/cloud.hpp"
#include "graspmap/cloud_io.hpp"
#include "graspmap/grasp.hpp"
#include "graspmap/gripper.hpp"
#include "graspmap/gripper_io.hpp"
#include "graspmap/map.hpp"
#include "graspmap/map_io.hpp"
#include "graspmap/object_input.hpp"
#include "graspmap/queries.hpp"

using namespace graspmap;
using nlohmann::json;

namespace {

// Points binned in cubes of side `radius`: "is any point within radius of q".
class Occupancy {
 public:
  Occupancy(const std::vector<Eigen::Vector3d>& points, double radius) : r_(radius) {
    for (const auto& p : points) bins_[key(cell(p))].push_back(p);
  }
  bool near(const Eigen::Vector3d& q) const {
    const Eigen::Vector3i c = cell(q);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = bins_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == bins_.end()) continue;
          for (const auto& p : it->second)
            if ((p - q).squaredNorm() <= r_ * r_) return true;
        }
    return false;
  }

 private:
  Eigen::Vector3i cell(const Eigen::Vector3d& p) const { return (p / r_).array().floor().cast<int>(); }
  static std::int64_t key(const Eigen::Vector3i& c) {
    return (std::int64_t(c.x() + (1 << 20)) << 42) | (std::int64_t(c.y() + (1 << 20)) << 21) |
           std::int64_t(c.z() + (1 << 20));
  }
  double r_;
  std::unordered_map<std::int64_t, std::vector<Eigen::Vector3d>> bins_;
};

}  // namespace

int main(int argc, char** argv) {
  std::string mesh, full_file, gripper_file = bench::default_gripper(), json_file;
  std::vector<std::pair<std::string, std::vector<std::string>>> sets;  // ids file, view clouds
  int points = 5000, threads = 0;
  double radius = 0.004;
  const bool parsed = bench::parse_options(argc, argv, [&](const std::string& a, bench::Args& args) {
    if (a == "--mesh")
      mesh = args.next();
    else if (a == "--full-map")
      full_file = args.next();
    else if (a == "--points")
      points = args.integer();
    else if (a == "--gripper")
      gripper_file = args.next();
    else if (a == "--radius")
      radius = args.number();
    else if (a == "--threads")
      threads = args.integer();
    else if (a == "--json")
      json_file = args.next();
    else if (a == "--set") {
      const std::string ids = args.next();
      std::stringstream list(args.next());
      std::vector<std::string> views;
      for (std::string v; std::getline(list, v, ',');) views.push_back(v);
      sets.emplace_back(ids, views);
    } else {
      return false;
    }
    return true;
  });
  if (!parsed) return 2;
  if (mesh.empty() || full_file.empty() || sets.empty()) {
    fmt::print(
        stderr,
        "usage: partial_views --mesh MESH --full-map FULL.h5 [options] --set IDS.bin VIEW.pcd[,...] ...\n");
    return 2;
  }
  if (threads <= 0) threads = int(std::max(1u, std::thread::hardware_concurrency()));
  try {
    const GraspMap full = read_map(full_file);
    const GripperModel gripper = load_gripper(gripper_file);
    ObjectInputParams in;
    in.sampling.point_count = points;
    const ObjectModel object = load_object(mesh, in);
    if (object.size() != full.object_points ||
        !object.input_from_object().matrix().isApprox(full.input_from_object, 1e-12))
      throw Error(fmt::format("{}: not a map of {} sampled to {} points", full_file, mesh, points));
    SimulationParams sim_params;
    if (full.parameters.count("collision_margin"))
      sim_params.collision_margin = full.parameters.at("collision_margin");
    if (full.parameters.count("compliance")) sim_params.compliance = full.parameters.at("compliance");
    const GraspSimulator sim(object, gripper, sim_params);

    // Every cell's contact patches on the full model (indices into the model's points).
    std::vector<std::vector<int>> patches(full.cells.size());
    std::vector<int> mismatch(std::size_t(threads), 0);
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
        SimulationWorkspace ws;
        GraspResult r;
        for (std::size_t i = std::size_t(t); i < full.cells.size(); i += std::size_t(threads)) {
          const MapCell& cell = full.cells[i];
          sim.simulate(object_from_wrist(cell), ws, r);
          if (r.status != GraspStatus::Grasp) ++mismatch[std::size_t(t)];
          for (std::size_t f = 0; f < r.fingers.size(); ++f) {
            if (f >= cell.finger_support.size() || int(r.fingers[f].patch.size()) != cell.finger_support[f])
              ++mismatch[std::size_t(t)];
            patches[i].insert(patches[i].end(), r.fingers[f].patch.begin(), r.fingers[f].patch.end());
          }
        }
      });
    for (auto& t : pool) t.join();
    int mismatches = 0;
    for (int m : mismatch) mismatches += m;
    if (mismatches > 0)
      throw Error(
          fmt::format("{}: {} cells do not re-simulate to the stored contacts (different gripper "
                      "or parameters?)",
                      full_file, mismatches));

    const Eigen::Isometry3d object_from_input(Eigen::Matrix4d(full.input_from_object.inverse()));
    json out_sets = json::array();
    for (const auto& [ids_file, views] : sets) {
      std::vector<Eigen::Vector3d> seen;
      for (const auto& v : views)
        for (const auto& p : read_cloud(v).points) seen.push_back(object_from_input * p);
      const Occupancy occupancy(seen, radius);
      std::vector<char> point_seen(object.size());
      std::size_t model_points_seen = 0;
      for (std::size_t i = 0; i < object.size(); ++i)
        model_points_seen += point_seen[i] = occupancy.near(object.points()[i]);
      std::vector<std::int64_t> ids;
      for (std::size_t i = 0; i < full.cells.size(); ++i) {
        bool all_seen = true;
        for (int k : patches[i]) all_seen = all_seen && point_seen[std::size_t(k)];
        if (all_seen) ids.push_back(full.cells[i].cell_id);
      }
      AtomicFile out(ids_file);
      out.write(
          std::string_view(reinterpret_cast<const char*>(ids.data()), ids.size() * sizeof(std::int64_t)));
      out.commit();
      out_sets.push_back({{"ids", ids_file},
                          {"views", views},
                          {"view_points", seen.size()},
                          {"model_points_observed", model_points_seen},
                          {"observed_side_cells", ids.size()}});
    }
    json j = {{"full_map", full_file},
              {"radius", radius},
              {"model_points", object.size()},
              {"full_cells", full.cells.size()},
              {"sets", out_sets}};
    fmt::print("{}\n", j.dump(1));
    if (!json_file.empty()) bench::write_json(j, json_file);
  } catch (const Error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
