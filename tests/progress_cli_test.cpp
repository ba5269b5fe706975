// `graspmap compute` progress on a stderr that is not a terminal: with GRASPMAP_PROGRESS_INTERVAL=0
// every report is a line (no waiting), labelled by its stage, with its rate and ETA; -q prints
// none, and --json keeps stdout JSON only.
#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "analytic_shapes.hpp"
#include "cli_runner.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

using test::run_cli;

/// A sphere of 20000 points without normals (so that they are estimated) nor viewpoint, as XYZ.
std::string sphere_without_normals(const test::TempDir& dir) {
  std::ostringstream text;
  text.precision(17);
  for (const auto& p : test::sphere_cloud(0.03, 20000).points)
    text << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  return dir.write("sphere.xyz", text.str());
}

std::string compute_args(const std::string& cloud, const std::string& out, const std::string& extra) {
  return "compute " + cloud + " --resolution 0.01 --orientations 72 -o " + out + " " + extra;
}

/// Sets GRASPMAP_PROGRESS_INTERVAL for the CLI runs of one test.
struct EveryReport {
  EveryReport() { setenv("GRASPMAP_PROGRESS_INTERVAL", "0", 1); }
  ~EveryReport() { unsetenv("GRASPMAP_PROGRESS_INTERVAL"); }
};

TEST(CliProgress, ComputePrintsLinesForEveryStageWithRateAndEta) {
  test::TempDir dir;
  const std::string cloud = sphere_without_normals(dir);
  const EveryReport every;
  const test::CliRun r = run_cli(compute_args(cloud, dir.file("m.h5"), ""), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::regex line(
      R"(^(reading|normals|object model|map setup|candidates|evaluation|writing): \d+\.\d% \(.* of .*\) in )"
      R"(\d+\.\d s, .* (MB|points|steps|orientations|cells)/s, (ETA .*|done)$)");
  std::set<std::string> stages, with_eta, done;
  std::istringstream err(r.err);
  for (std::string l; std::getline(err, l);) {
    ASSERT_TRUE(std::regex_match(l, line)) << "not a progress line: " << l;
    const std::string stage = l.substr(0, l.find(':'));
    stages.insert(stage);
    if (std::regex_search(l, std::regex(R"(ETA \d)"))) with_eta.insert(stage);
    if (l.ends_with(", done")) done.insert(stage);
  }
  const std::set<std::string> all = {"reading",    "normals",    "object model", "map setup",
                                     "candidates", "evaluation", "writing"};
  EXPECT_EQ(stages, all) << r.err;
  EXPECT_EQ(done, all) << r.err;  // every stage ends with its 100% line
  for (const char* s : {"normals", "candidates", "evaluation"}) EXPECT_TRUE(with_eta.count(s)) << s;
  EXPECT_NE(r.out.find("map written to"), std::string::npos);
}

TEST(CliProgress, QuietPrintsNoneAndJsonKeepsStdoutJson) {
  test::TempDir dir;
  const std::string cloud = sphere_without_normals(dir);
  const EveryReport every;
  test::CliRun r = run_cli(compute_args(cloud, dir.file("m.h5"), "-q"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  r = run_cli(compute_args(cloud, dir.file("m.h5"), "--json"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::accept(r.out)) << r.out;
  EXPECT_NE(r.err.find("evaluation: "), std::string::npos);  // progress still on stderr
  r = run_cli(compute_args(cloud, dir.file("m.h5"), "--json -q"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
}

}  // namespace
}  // namespace graspmap
