// `graspmap view` (docs/viewer.md, docs/cli.md): the page of one map, and its errors — a missing
// or foreign map, an object file that is gone (the message names --cloud), an output folder that
// does not exist — each one line on stderr and exit 1.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "design_files.hpp"
#include "graspmap/map_view.hpp"

namespace graspmap::test {
namespace {

namespace fs = std::filesystem;

/// A coarse map of the analytic box, computed by the CLI: `dir`/map.h5 of `dir`/objects/box.xyz.
std::string box_map(const TempDir& dir) {
  write_design_objects(dir);
  const CliRun r = run_cli("compute " + dir.file("objects/box.xyz") + " -o " + dir.file("map.h5") +
                               " --resolution 0.012 --orientations 72 --threads 2 -q",
                           dir);
  EXPECT_EQ(r.code, 0) << r.err;
  return dir.file("map.h5");
}

void expect_one_error_line(const CliRun& r, const std::string& part) {
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST(ViewCli, WritesThePageOfAMap) {
  TempDir dir;
  const std::string map = box_map(dir);
  const CliRun r = run_cli("view " + map + " -o " + dir.file("view.html") + " -n 12 --json", dir);
  if (!viewer_available()) {
    expect_one_error_line(r, "has no 3D viewer");
    return;
  }
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json out = nlohmann::json::parse(r.out);
  EXPECT_EQ(out["grasps"], 12);
  EXPECT_EQ(out["cloud"], dir.file("objects/box.xyz"));
  EXPECT_GT(out["points"].get<int>(), 100);
  const std::string page = slurp(dir.file("view.html"));
  EXPECT_NE(page.find("id=\"graspmap-view-data\""), std::string::npos);
  EXPECT_EQ(page.find("http://"), page.find("http://www.w3.org/"));  // no link out but the SVG namespace
  EXPECT_EQ(page.find("https://"), std::string::npos);

  // The object file moved: --cloud names it.
  fs::rename(dir.file("objects/box.xyz"), dir.file("moved.xyz"));
  const CliRun gone = run_cli("view " + map + " -o " + dir.file("view2.html"), dir);
  expect_one_error_line(gone, "map.h5: its object file");
  EXPECT_NE(gone.err.find("--cloud"), std::string::npos) << gone.err;
  EXPECT_FALSE(fs::exists(dir.file("view2.html")));
  const CliRun moved =
      run_cli("view " + map + " -o " + dir.file("view2.html") + " --cloud " + dir.file("moved.xyz"), dir);
  EXPECT_EQ(moved.code, 0) << moved.err;
  EXPECT_TRUE(fs::exists(dir.file("view2.html")));
}

TEST(ViewCli, BadInputsAreOneErrorLine) {
  TempDir dir;
  const std::string missing = "view " + dir.file("missing.h5") + " -o " + dir.file("v.html");
  if (!viewer_available()) {  // every run fails on the missing viewer first
    expect_one_error_line(run_cli(missing, dir), "has no 3D viewer");
    return;
  }
  expect_one_error_line(run_cli(missing, dir), "missing.h5");
  dir.write("not-a-map.h5", "hello");
  expect_one_error_line(run_cli("view " + dir.file("not-a-map.h5") + " -o " + dir.file("v.html"), dir),
                        "not-a-map.h5");
  const std::string map = box_map(dir);
  expect_one_error_line(run_cli("view " + map + " -o " + dir.file("no/such/folder/v.html"), dir), "v.html");
  expect_one_error_line(
      run_cli("view " + map + " -o " + dir.file("v.html") + " --cloud " + dir.file("none.xyz"), dir),
      "none.xyz");
  EXPECT_EQ(run_cli("view " + map + " -n -1", dir).code, 2);
}

}  // namespace
}  // namespace graspmap::test
