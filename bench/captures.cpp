// Segmentation of a real capture, for the study: the points read (NaNs dropped), and with
// --segment the cluster segment_object keeps by default (the largest after removing the dominant
// plane) and, with --pick, the one nearest the pick point: its size, centroid and extent in the
// input (sensor) frame. The same calls graspmap compute --segment [--pick] makes.
// Usage: captures FILE [--segment] [--pick x,y,z] [--json OUT]
#include <fmt/core.h>

#include <Eigen/Geometry>
#include <sstream>

#include "bench_util.hpp"
#include "graspmap/cloud.hpp"
#include "graspmap/cloud_io.hpp"
#include "graspmap/preprocess.hpp"

using namespace graspmap;
using nlohmann::json;

namespace {

json describe(const Cloud& c, double seconds) {
  Eigen::AlignedBox3d box;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : c.points) {
    box.extend(p);
    mean += p;
  }
  mean /= double(std::max<std::size_t>(1, c.points.size()));
  const Eigen::Vector3d size = box.sizes();
  return {{"points", c.points.size()},
          {"centroid", {mean.x(), mean.y(), mean.z()}},
          {"extent", {size.x(), size.y(), size.z()}},
          {"seconds", seconds}};
}

}  // namespace

int main(int argc, char** argv) {
  std::string file, json_file, pick_text;
  bool segment = false;
  const bool parsed = bench::parse_options(argc, argv, [&](const std::string& a, bench::Args& args) {
    if (a == "--segment")
      segment = true;
    else if (a == "--pick")
      pick_text = args.next();
    else if (a == "--json")
      json_file = args.next();
    else if (!a.starts_with("--") && file.empty())
      file = a;
    else
      return false;
    return true;
  });
  if (!parsed) return 2;
  if (file.empty()) {
    fmt::print(stderr, "usage: captures FILE [--segment] [--pick x,y,z] [--json OUT]\n");
    return 2;
  }
  try {
    double t0 = bench::wall_seconds();
    const Cloud cloud = read_cloud(file);
    json j = {{"file", file}, {"read", describe(cloud, bench::wall_seconds() - t0)}};
    if (segment) {
      SegmentParams params;
      t0 = bench::wall_seconds();
      const Cloud largest = segment_object(cloud, params);
      j["largest"] = describe(largest, bench::wall_seconds() - t0);
      if (!pick_text.empty()) {
        Eigen::Vector3d pick;
        std::stringstream in(pick_text);
        char comma = 0;
        if (!(in >> pick.x() >> comma >> pick.y() >> comma >> pick.z()))
          throw Error(fmt::format("--pick: expected x,y,z, got '{}'", pick_text));
        params.pick = pick;
        t0 = bench::wall_seconds();
        const Cloud picked = segment_object(cloud, params);
        j["picked"] = describe(picked, bench::wall_seconds() - t0);
        j["pick"] = {pick.x(), pick.y(), pick.z()};
      }
    }
    fmt::print("{}\n", j.dump(1));
    if (!json_file.empty()) bench::write_json(j, json_file);
  } catch (const Error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
