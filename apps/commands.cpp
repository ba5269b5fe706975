// The subcommands: load, call the library, print. Output formats: docs/cli.md.
#include "commands.hpp"

#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "graspmap/atomic_file.hpp"
#include "graspmap/cloud_io.hpp"
#include "graspmap/error.hpp"
#include "graspmap/file_hash.hpp"
#include "graspmap/grade_weights_io.hpp"
#include "graspmap/gripper.hpp"
#include "graspmap/gripper_io.hpp"
#include "graspmap/input_file.hpp"
#include "graspmap/map_io.hpp"
#include "graspmap/queries.hpp"
#include "json_output.hpp"
#include "parameter_flags.hpp"
#include "progress_bar.hpp"
#include "quality_report.hpp"
#include "shipped_grippers.hpp"

namespace graspmap::cli {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<double> parse_numbers(const std::string& text, std::size_t count, const std::string& option,
                                  const std::string& form) {
  const auto refuse = [&] {
    throw Error(fmt::format("{}: expected {} ({} numbers), got '{}'", option, form, count, text));
  };
  std::vector<double> v;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    if (v.size() == count) refuse();
    try {
      std::size_t used = 0;
      v.push_back(std::stod(part, &used));
      if (used != part.size() || !std::isfinite(v.back())) refuse();
    } catch (const std::exception&) {
      refuse();
    }
  }
  if (v.size() != count || text.back() == ',') refuse();
  return v;
}

Eigen::Vector3d parse_vector3(const std::string& text, const std::string& option) {
  const std::vector<double> v = parse_numbers(text, 3, option, "x,y,z");
  return {v[0], v[1], v[2]};
}

void parse_support(const std::string& text, SupportParams& support) {
  graspmap::parse_support(text, support, "--support");
}

std::string support_text(const GraspMap& map) {
  if (!map.support) return "support: none (grasps from every side)";
  const SupportPlane& s = *map.support;
  return fmt::format(
      "support: plane n = [{:+.4f} {:+.4f} {:+.4f}], offset {:+.4f} m (object frame; n . p + offset = 0)",
      s.normal.x(), s.normal.y(), s.normal.z(), s.offset);
}

namespace {

// The flag column of a cell line: only for maps whose flags were computed.
std::string unobserved_text(const GraspMap& map, const MapCell& cell) {
  if (map.observation != Observation::SingleView) return "";
  if (cell.unobserved == 0) return "  observed";
  std::string fingers;
  for (int f = 0; f < 8; ++f)
    if (cell.unobserved & (1u << f))
      fingers +=
          (fingers.empty() ? "" : ",") + std::to_string(f + 1) + (f == 7 && map.finger_count > 8 ? "+" : "");
  return "  UNOBSERVED fingers " + fingers;
}

// One line on the observation flags (docs/observation.md).
std::string observation_text(const GraspMap& map, std::int64_t flagged) {
  if (map.observation == Observation::SingleView) {
    const double pct = map.cells.empty() ? 0.0 : 100.0 * double(flagged) / double(map.cells.size());
    std::string vp;
    if (map.viewpoint)
      vp = fmt::format(", viewpoint [{:+.4f} {:+.4f} {:+.4f}] m (object frame)", map.viewpoint->x(),
                       map.viewpoint->y(), map.viewpoint->z());
    return fmt::format(
        "unobserved: {} of {} graspable cells ({:.1f}%) close a finger through space the sensor did not "
        "see{}",
        flagged, map.cells.size(), pct, vp);
  }
  if (map.observation == Observation::Complete)
    return "unobserved: not computed: complete model (no viewpoint)";
  if (map.observation == Observation::NotComputed) return "unobserved: not computed (switched off)";
  return "unobserved: not computed (the map predates observation flags)";
}

std::int64_t count_unobserved(const GraspMap& map) {
  std::int64_t n = 0;
  for (const MapCell& c : map.cells) n += c.unobserved != 0;
  return n;
}

void print_cell_text(const GraspMap& map, const MapCell& cell, int rank) {
  const Eigen::Isometry3d input_pose = cell_pose_in_input(map, cell);
  const Eigen::Quaterniond qi(input_pose.linear());
  const Eigen::Quaterniond& q = cell.rotation;
  const Eigen::Vector3d t = input_pose.translation();
  fmt::print("#{:<3} grade {:.4f}  cell {}{}\n", rank, cell.measures[kGrade], cell.cell_id,
             unobserved_text(map, cell));
  fmt::print(
      "     object frame: position [{:+.4f} {:+.4f} {:+.4f}] m  quaternion (w,x,y,z) "
      "[{:+.4f} {:+.4f} {:+.4f} {:+.4f}]\n",
      cell.position.x(), cell.position.y(), cell.position.z(), q.w(), q.x(), q.y(), q.z());
  fmt::print(
      "     input frame:  position [{:+.4f} {:+.4f} {:+.4f}] m  quaternion (w,x,y,z) "
      "[{:+.4f} {:+.4f} {:+.4f} {:+.4f}]\n",
      t.x(), t.y(), t.z(), qi.w(), qi.x(), qi.y(), qi.z());
  std::string line = "     ";
  for (int m = 1; m < kMeasureCount; ++m)  // NaN: not computed (wrench measures without --wrench)
    if (!std::isnan(cell.measures[m]))
      line += fmt::format("{}={:.4g} ", measure_names()[m], cell.measures[m]);
  fmt::print("{}\n", line);
}

}  // namespace

int run_compute(const ComputeOptions& options) {
  const std::string gripper_file = resolve_gripper(options.gripper);
  for (const std::string& input : {options.input, gripper_file, options.weights_file, options.reference})
    protect_input(input);
  check_output_path(options.output);  // before the long work: a bad -o fails at once
  GripperModel gripper = load_gripper(gripper_file);
  ObjectInputParams object_params = options.object;
  MapParams params = options.map;
  if (!options.reference.empty()) {  // the reference map's object frame and grid
    const GraspMap reference = read_map(options.reference);
    object_params.object.input_from_object = reference.input_from_object;
    params.grid = reference.grid;
    // ... and its support, so that the two maps judge the same cells against the same plane.
    const Eigen::Isometry3d input_from_object(reference.input_from_object);
    if (reference.support)
      object_params.object.support = reference.support->transformed(input_from_object);
    else
      object_params.support.mode = SupportMode::None;
  }
  const auto warn = [](const std::string& w) {
    std::cerr << "graspmap: warning: " << with_option_names(w) << "\n";
  };
  // One bar for every stage: reading, segmentation, normals, candidates, evaluation, writing.
  ProgressBar bar(!options.quiet);
  const ObjectModel object = load_object(options.input, object_params, bar.callback(), warn);
  if (!options.weights_file.empty()) params.weights = load_grade_weights(options.weights_file);
  GraspMap map = build_map(object, gripper, params, bar.callback());
  map.input_file = options.input;
  map.input_hash = file_fnv1a64(options.input);
  write_map(map, options.output, bar.callback());
  bar.finish();
  const auto best = best_cells(map, 1);
  if (options.json) {
    json j = map_summary_json(map, options.output, summarize(map, 1));
    j["reference"] = options.reference.empty() ? json(nullptr) : json(options.reference);
    std::cout << j.dump(2) << "\n";
  } else {
    fmt::print("graspmap {}: {} scan of {} ({} points) with {}\n", map.version, to_string(map.method),
               options.input, map.object_points, gripper.name);
    fmt::print("grid: {} x {} x {} voxels of {:.4f} m x {} orientations = {} cells\n", map.grid.dims.x(),
               map.grid.dims.y(), map.grid.dims.z(), map.grid.resolution, map.grid.orientation_count,
               map.counts.cells_in_grid);
    if (!options.reference.empty()) fmt::print("object frame and grid from {}\n", options.reference);
    fmt::print("{}\n", support_text(map));
    fmt::print("evaluated {} cells, {} collision-free, {} graspable in {:.2f} s\n",
               map.counts.cells_evaluated, map.counts.cells_collision_free, map.counts.cells_graspable,
               map.timings["total"]);
    if (map.observation == Observation::SingleView)
      fmt::print("{}\n", observation_text(map, count_unobserved(map)));
    if (!best.empty()) print_cell_text(map, *best.front(), 1);
    if (map.cells.empty() && map.counts.cells_collision_free > 0)
      fmt::print(
          "no grasp passed the acceptance tests (docs/map-builder.md); --min-support 0 "
          "--max-centroid-distance 1 --max-push 1 --max-friction-load inf --keep-outside-friction-cone keeps "
          "every touching cell\n");
    fmt::print("map written to {}\n", options.output);
  }
  if (map.cells.empty() && !object.warnings().empty())
    warn("the map has no graspable cell; the warning above on " + options.input + " may be why");
  return 0;
}

namespace {

/// Where `scan` writes view i of `count`: OUTPUT itself for one view, else view.pcd ->
/// view-000.pcd, view-001.pcd, ...
std::string scan_output_path(const std::string& output, std::size_t i, std::size_t count) {
  if (count == 1) return output;
  const fs::path out(output);
  return (out.parent_path() / fmt::format("{}-{:03d}{}", out.stem().string(), i, out.extension().string()))
      .string();
}

}  // namespace

int run_scan(const ScanCommandOptions& options) {
  protect_input(options.mesh);
  const std::size_t count = options.views > 0 ? std::size_t(options.views) : 1;
  for (std::size_t i = 0; i < count; ++i) check_output_path(scan_output_path(options.output, i, count));
  ProgressBar bar(!options.quiet);
  const Mesh mesh = read_mesh(options.mesh, bar.callback());
  bar.finish();
  Eigen::AlignedBox3d bounds;
  for (const auto& v : mesh.vertices) bounds.extend(v);
  const Eigen::Vector3d target =
      options.target.empty() ? bounds.center() : parse_vector3(options.target, "--target");
  std::vector<View> views;
  if (options.views > 0) {
    views = views_on_sphere(options.views, options.distance, target);
  } else {
    const Eigen::Vector3d direction = parse_vector3(options.direction, "--direction");
    if (!(direction.norm() > 0)) throw Error("--direction: must be a non-zero vector");
    views.push_back(view_from_direction(direction, options.distance, target));
  }
  const std::vector<DepthScan> scans = scan_mesh(mesh, views, options.scan);
  PcdWriteOptions pcd;
  pcd.binary = !options.ascii;
  json written = json::array();
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const std::string path = scan_output_path(options.output, i, scans.size());
    write_pcd(scans[i], path, pcd);
    const Eigen::Vector3d eye = scans[i].view.origin();
    if (options.json)
      written.push_back({{"file", path},
                         {"width", scans[i].width},
                         {"height", scans[i].height},
                         {"valid_points", scans[i].valid_count()},
                         {"viewpoint", {eye.x(), eye.y(), eye.z()}}});
    else
      fmt::print("{}: {} x {} organised, {} valid points, viewpoint [{:+.4f} {:+.4f} {:+.4f}]\n", path,
                 scans[i].width, scans[i].height, scans[i].valid_count(), eye.x(), eye.y(), eye.z());
  }
  if (options.json) std::cout << json{{"mesh", options.mesh}, {"views", written}}.dump(2) << "\n";
  return 0;
}

int run_info(const ViewOptions& options) {
  const GraspMap map = read_map(options.map);
  const MapSummary summary = summarize(map, options.k);
  if (options.json) {
    const json j = map_summary_json(map, options.map, summary);
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  fmt::print("map {}: {} scan, graspmap {}, gripper {}\n", options.map, to_string(map.method), map.version,
             map.gripper_name);
  fmt::print("input {} (FNV-1a {}), {} points\n", map.input_file, map.input_hash, map.object_points);
  fmt::print("grid: {} x {} x {} voxels of {:.4f} m x {} orientations = {} cells\n", map.grid.dims.x(),
             map.grid.dims.y(), map.grid.dims.z(), map.grid.resolution, map.grid.orientation_count,
             map.counts.cells_in_grid);
  fmt::print("cells: {} evaluated, {} collision-free, {} graspable\n", map.counts.cells_evaluated,
             map.counts.cells_collision_free, map.counts.cells_graspable);
  fmt::print("{}\n", observation_text(map, summary.cells_unobserved));
  fmt::print("{}\n", support_text(map));
  fmt::print("grade histogram:\n");
  const auto& h = summary.grade_histogram;
  for (std::size_t b = 0; b < h.size(); ++b)
    fmt::print("  [{:.1f}, {:.1f}{} {:>8}\n", double(b) / double(h.size()), double(b + 1) / double(h.size()),
               b + 1 == h.size() ? "]" : ")", h[b]);
  fmt::print("timings:");
  for (const auto& [name, seconds] : map.timings) fmt::print(" {} {:.3f} s;", name, seconds);
  fmt::print("\nbest poses:\n");
  int rank = 1;
  for (const MapCell& c : summary.top_cells) print_cell_text(map, c, rank++);
  return 0;
}

int run_best(const ViewOptions& options) {
  const GraspMap map = read_map(options.map);
  CellFilter filter;
  filter.observed_only = options.observed_only;
  const auto best = best_cells(map, options.k, filter);
  if (options.json) {
    std::cout << json{{"file", options.map},
                      {"quaternion_order", "wxyz"},
                      {"observation", observation_name(map)},
                      {"observed_only", options.observed_only},
                      {"best", grasps_json(map, best)}}
                     .dump(2)
              << "\n";
    return 0;
  }
  fmt::print("{} best of {} graspable cells{} in {} (quaternions as w, x, y, z)\n", best.size(),
             map.cells.size(), options.observed_only ? " (observed only)" : "", options.map);
  int rank = 1;
  for (const MapCell* c : best) print_cell_text(map, *c, rank++);
  return 0;
}

int run_compare(const ViewOptions& options) {
  const GraspMap a = read_map(options.map);
  const GraspMap b = read_map(options.other_map);
  const MapComparison c = compare_maps(a, b);
  if (options.json) {
    std::cout << json{{"a", options.map},
                      {"b", options.other_map},
                      {"a_graspable", c.a_graspable},
                      {"b_graspable", c.b_graspable},
                      {"shared", c.shared},
                      {"recall", c.recall},
                      {"weighted_recall", c.weighted_recall},
                      {"top10_recall", c.top10_recall},
                      {"shared_identical", c.shared_identical},
                      {"shared_different", c.shared_different}}
                     .dump(2)
              << "\n";
    return 0;
  }
  fmt::print("A = {} ({} graspable), B = {} ({} graspable), {} shared\n", options.map, c.a_graspable,
             options.other_map, c.b_graspable, c.shared);
  // NaN: B has no graspable cell, so there is nothing to recall (JSON: null).
  const auto recall = [](double r) {
    return std::isnan(r) ? std::string("undefined (B has no graspable cells)") : fmt::format("{:.4f}", r);
  };
  fmt::print("recall of B's graspable cells in A: {}\n", recall(c.recall));
  fmt::print("grade-weighted recall:              {}\n", recall(c.weighted_recall));
  fmt::print("recall of B's top 10% cells:        {}\n", recall(c.top10_recall));
  fmt::print("shared cells identical:             {}{}\n", c.shared_identical ? "yes" : "no",
             c.shared_identical ? "" : fmt::format(" ({} differ)", c.shared_different));
  return 0;
}

int run_quality(const std::string& contacts_file) {
  std::cout << quality_report_json(read_input_file(contacts_file), contacts_file) << "\n";
  return 0;
}

}  // namespace graspmap::cli
