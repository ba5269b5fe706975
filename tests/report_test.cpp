// The report pages (docs/viewer.md, docs/design.md "Report"): the 3D view's data (outline boxes in
// the right frames, the best grasps in (w, x, y, z) order, thinning), the Pareto front, the
// inlined data that no text can break out of, and a design report that shows every metric of
// summary.json, including one this code has never heard of.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "design_files.hpp"
#include "graspmap/design.hpp"
#include "graspmap/design_report.hpp"
#include "graspmap/error.hpp"
#include "graspmap/grasp_formats.hpp"
#include "graspmap/gripper_io.hpp"
#include "graspmap/map_io.hpp"
#include "graspmap/map_view.hpp"
#include "graspmap/queries.hpp"
#include "report/svg_charts.hpp"
#include "report/view_data.hpp"

namespace graspmap::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// The study of design_files.hpp, run, with its summary: OUT in `dir`/out.
std::string run_small_study(const TempDir& dir) {
  DesignLoadOptions o;
  o.gripper_dir = source_gripper_dir();
  const DesignStudy study = load_design(write_design_file(dir), o);
  const std::string out = dir.file("out");
  const DesignRun run = run_design(study, out);
  EXPECT_EQ(run.failed, 0);
  write_design_summary(study, run, out);
  return out;
}

/// The JSON between <script type="application/json" id="graspmap-view-data"> and </script>.
json page_data(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"graspmap-view-data\">";
  const std::size_t begin = page.find(open);
  if (begin == std::string::npos) return nullptr;
  const std::size_t end = page.find("</script>", begin);
  return json::parse(page.substr(begin + open.size(), end - begin - open.size()));
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(ReportParetoFront, KeepsTheNonDominatedDesigns) {
  const double nan = std::nan("");
  // x smaller is better, y larger is better.
  const std::vector<report::ParetoPoint> points = {
      {"small-poor", 60, 0.2}, {"mid-good", 85, 0.6}, {"big-same", 110, 0.6},  // dominated by mid-good
      {"mid-worse", 85, 0.5},                                                  // dominated by mid-good
      {"big-best", 110, 0.9},  {"twin", 60, 0.2},  // equal to small-poor: both kept
      {"no-value", nan, 1.0}};
  const std::vector<bool> front = report::pareto_front(points);
  EXPECT_EQ(front, (std::vector<bool>{true, true, false, false, true, true, false}));
  const std::string svg = report::pareto_svg("t", "x", "y", points);
  EXPECT_EQ(count(svg, "class=\"pareto-front\""), 4u);
  EXPECT_EQ(count(svg, "class=\"dominated\""), 2u);  // the NaN point is not drawn
}

TEST(ReportViewData, ThinningKeepsEveryKthPointAndAtMostTheLimit) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 10; ++i) points.emplace_back(i, 0, 0);
  const auto three = report::thinned(points, 3);  // stride 4: 0, 4, 8
  ASSERT_EQ(three.size(), 3u);
  EXPECT_EQ(three[1].x(), 4);
  EXPECT_EQ(report::thinned(points, 10).size(), 10u);
  EXPECT_EQ(report::thinned(points, 0).size(), 0u);
}

TEST(ReportViewData, OutlineBoxesMapThePadFaceToTheFingersPadCentre) {
  const GripperModel gripper = load_gripper(source_gripper_dir() + "/robotiq-2f85.yaml");
  const json g = report::gripper_json(gripper);
  ASSERT_EQ(g["boxes"][0]["finger"], -1);  // the palm first, in the wrist frame
  int pads = 0;
  for (const json& box : g["boxes"]) {
    const int f = box["finger"];
    if (f < 0) continue;
    const std::vector<double> m = box["wrist_from_local"];  // rows of [R t]
    const std::vector<double> lo = box["lo"], hi = box["hi"];
    if (hi[0] != 0 || std::abs(lo[2] + hi[2]) > 1e-6) continue;  // the pad: face at local x = 0, centred
    ++pads;
    // The local origin (the open pad face's centre) is the finger's pad_center in the wrist frame,
    // and local x is its closing direction.
    const Eigen::Vector3d origin(m[3], m[7], m[11]), x_axis(m[0], m[4], m[8]);
    EXPECT_LT((origin - gripper.fingers[std::size_t(f)].pad_center).norm(), 1e-6) << f;
    EXPECT_LT((x_axis - gripper.fingers[std::size_t(f)].closing.normalized()).norm(), 1e-9) << f;
  }
  EXPECT_EQ(pads, 2);
  EXPECT_NEAR(open_width(gripper), 0.085, 0.002);
}

TEST(ReportViewData, GraspsAreTheBestCellsWithTheirQuaternionScalarFirst) {
  TempDir dir;
  const std::string out = run_small_study(dir);
  const json summary = json::parse(slurp(out + "/summary.json"));
  const GraspMap map = read_map(out + "/" + summary["designs"][1]["objects"][0]["map"].get<std::string>());
  const json grasps = report::grasps_json(map, 5);
  const auto best = best_cells(map, 5);
  ASSERT_EQ(grasps.size(), best.size());
  ASSERT_GT(best.size(), 0u);
  for (std::size_t i = 0; i < best.size(); ++i) {
    EXPECT_EQ(grasps[i]["grade"].get<double>(), best[i]->measures[kGrade]);
    EXPECT_NEAR(std::abs(grasps[i]["q"][0].get<double>()), std::abs(best[i]->rotation.w()), 1e-12);
    EXPECT_NEAR(grasps[i]["q"][3].get<double>() * best[i]->rotation.w(),
                best[i]->rotation.z() * grasps[i]["q"][0].get<double>(), 1e-12);
    EXPECT_EQ(grasps[i]["travel"].size(), std::size_t(map.finger_count));
  }
}

TEST(ReportDesign, ShowsEveryMetricOfTheSummaryIncludingNewOnes) {
  TempDir dir;
  const std::string out = run_small_study(dir);
  // A metric another part of graspmap may add (e.g. physics success): it gets its column, its bar
  // chart, its small multiples and, being a success rate, a Pareto view, with no code change.
  json summary = json::parse(slurp(out + "/summary.json"));
  for (json& d : summary["designs"]) {
    d["aggregate"]["physics_success"] = 0.75;
    for (json& o : d["objects"]) o["physics_success"] = 0.5;
  }
  dir.write("out/summary.json", summary.dump(2));
  const std::string page = design_report_html(out);
  for (const char* metric : {"object_coverage", "approach_coverage", "epsilon_top", "physics_success"})
    EXPECT_NE(page.find(std::string("<div class=\"chart\" data-metric=\"") + metric + "\""),
              std::string::npos)
        << metric;
  EXPECT_NE(page.find("<div class=\"multiples\" data-metric=\"physics_success\""), std::string::npos);
  EXPECT_NE(page.find("<div class=\"chart pareto\" data-metric=\"physics_success\""), std::string::npos);
  EXPECT_NE(page.find("<div class=\"chart pareto\" data-metric=\"object_coverage\""), std::string::npos);
  EXPECT_NE(page.find("<th>physics_success</th>"), std::string::npos);
  if (!viewer_available()) {
    EXPECT_NE(page.find("id=\"graspmap-no-viewer\""), std::string::npos);
    return;
  }
  const json data = page_data(page);
  ASSERT_TRUE(data.is_object());
  EXPECT_EQ(data["scenes"].size(), 4u);  // every (design, object)
  EXPECT_EQ(data["clouds"].size(), 2u);  // one per object
  EXPECT_EQ(data["grippers"].size(), 2u);
  for (const json& c : data["clouds"]) {
    EXPECT_EQ(c["points"].size() % 3, 0u);
    EXPECT_GT(c["points"].size(), 0u);
    EXPECT_TRUE(c["plane"].is_array());  // the analytic objects rest on their lowest point
  }
  for (const json& s : data["scenes"]) EXPECT_LE(s["grasps"].size(), 20u);
}

TEST(ReportDesign, AFailedJobIsListedAndLeftOutOfTheView) {
  TempDir dir;
  const std::string out = run_small_study(dir);
  json summary = json::parse(slurp(out + "/summary.json"));
  json& failed = summary["designs"][0]["objects"][0];
  failed = {{"object", failed["object"]},
            {"status", "failed"},
            {"map", failed["map"]},
            {"seconds", 0.1},
            {"error", "objects/box.xyz: <broken> file"}};
  dir.write("out/summary.json", summary.dump(2));
  const std::string page = design_report_html(out);
  EXPECT_NE(page.find("<ul class=\"failed\">"), std::string::npos);
  EXPECT_NE(page.find("&lt;broken&gt; file"), std::string::npos);
  if (viewer_available()) {
    EXPECT_EQ(page_data(page)["scenes"].size(), 3u);
  }
}

TEST(ReportDesign, AMissingOrForeignSummaryIsOneErrorNamingIt) {
  TempDir dir;
  EXPECT_NE(error_message([&] { design_report_html(dir.path().string()); }).find("summary.json"),
            std::string::npos);
  dir.write("summary.json", "{\"format\": \"something-else\"}");
  EXPECT_NE(error_message([&] { design_report_html(dir.path().string()); }).find("not a design summary"),
            std::string::npos);
  dir.write("summary.json", "{not json");
  EXPECT_NE(error_message([&] { design_report_html(dir.path().string()); }).find("summary.json: not JSON"),
            std::string::npos);
}

TEST(MapView, WritesThePageWithTheObjectInTheObjectFrame) {
  TempDir dir;
  const std::string out = run_small_study(dir);
  const json summary = json::parse(slurp(out + "/summary.json"));
  const std::string map_path = out + "/" + summary["designs"][0]["objects"][1]["map"].get<std::string>();
  if (!viewer_available()) {
    EXPECT_EQ(error_message([&] { write_map_view(map_path, dir.file("view.html")); }), kNoViewerMessage);
    return;
  }
  GraspMap map = read_map(map_path);
  // A name that would end the data's <script> element if it were inlined as it is.
  map.gripper_name = "jaw</script><script>alert(1)</script>";
  const std::vector<Eigen::Vector3d> points = map_object_points(map, map_path, {});
  ASSERT_GT(points.size(), 100u);
  // The object frame's origin is the centroid of the points.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p / double(points.size());
  EXPECT_LT(mean.norm(), 2e-3);
  MapViewOptions options;
  options.top = 7;
  const std::string page = map_view_html(map, points, options);
  EXPECT_EQ(count(page, "</script>"), 2u);  // the data's and the viewer's, no more
  const json data = page_data(page);
  EXPECT_EQ(data["scenes"][0]["grasps"].size(), 7u);
  EXPECT_EQ(data["clouds"][0]["points"].size(), 3 * points.size());
  EXPECT_EQ(data["scenes"][0]["design"], map.gripper_name);
  write_map_view(map_path, dir.file("view.html"));
  EXPECT_TRUE(fs::is_regular_file(dir.file("view.html")));
}

TEST(MapView, AMissingObjectFileNamesTheMapAndTheCloudOption) {
  TempDir dir;
  const std::string out = run_small_study(dir);
  const json summary = json::parse(slurp(out + "/summary.json"));
  const std::string map_path = out + "/" + summary["designs"][0]["objects"][0]["map"].get<std::string>();
  GraspMap map = read_map(map_path);
  map.input_file = "gone/box.xyz";
  const std::string message = error_message([&] { map_object_points(map, map_path, {}); });
  EXPECT_NE(message.find(map_path + ": its object file 'gone/box.xyz'"), std::string::npos) << message;
  EXPECT_NE(message.find("--cloud"), std::string::npos) << message;
  MapViewOptions options;
  options.cloud = dir.file("none.xyz");
  EXPECT_NE(error_message([&] { map_object_points(map, map_path, options); }).find("none.xyz"),
            std::string::npos);
}

}  // namespace
}  // namespace graspmap::test
