// The command line end to end: exit codes, one-line errors, and the subcommands' outputs.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "analytic_shapes.hpp"
#include "cli_runner.hpp"
#include "graspmap/cloud_io.hpp"
#include "graspmap/map.hpp"
#include "graspmap/map_io.hpp"
#include "map_samples.hpp"
#include "parameter_flags.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

using test::CliRun;
using test::lines;
using test::run_cli;
using test::slurp;
using test::write_xyz;

// A 40 x 50 x 60 mm box with exact normals as an "x y z nx ny nz" file.
std::string write_box(const test::TempDir& dir) {
  return write_xyz(dir, "box.xyz", test::box_cloud({0.04, 0.05, 0.06}, 0.0025));
}

const std::string kGripper = test::shipped_gripper("robotiq-2f85");

TEST(Cli, HelpAndUsageErrors) {
  test::TempDir dir;
  CliRun r = run_cli("--help", dir);
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("compute"), std::string::npos);
  for (const char* sub : {"compute", "info", "best", "compare", "quality"}) {
    r = run_cli(std::string(sub) + " --help", dir);
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("--help"), std::string::npos) << sub;
  }
  EXPECT_NE(run_cli("compute --help", dir).out.find("--resolution"), std::string::npos);
  const std::string compute_help = run_cli("compute --help", dir).out;
  EXPECT_NE(compute_help.find(".pts"), std::string::npos);  // every input format is named
  EXPECT_EQ(compute_help.find("{false}"), std::string::npos) << "CLI11's flag syntax leaked into the help";
  EXPECT_EQ(run_cli("", dir).code, 2);
  EXPECT_EQ(run_cli("frobnicate", dir).code, 2);
  EXPECT_EQ(run_cli("compute", dir).code, 2);  // INPUT is required
  r = run_cli("compute x.pcd --method sideways", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1);
  EXPECT_EQ(run_cli("compute x.pcd --resolution -1", dir).code, 2);
}

// Every option made from a field table refuses NaN, inf (unless the field allows it) and a value
// below its range at parse time: exit 2 and one line that names the option.
TEST(Cli, TableOptionsRefuseNonFiniteAndOutOfRange) {
  test::TempDir dir;
  auto refuses = [&](const std::string& command, const char* flag, const char* value) {
    const CliRun r = run_cli(command + " " + flag + " " + value, dir);
    EXPECT_EQ(r.code, 2) << command << " " << flag << " " << value << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(flag), std::string::npos) << r.err;
  };
  int count = 0;
  for (auto flags : {cli::map_flags(), cli::simulation_flags(), cli::measure_flags(), cli::surface_flags(),
                     cli::acceptance_flags()})
    for (const cli::ParamFlag& f : flags) {
      refuses("compute x.xyz", f.flag, "nan");
      refuses("compute x.xyz", f.flag, "-1e9");
      ++count;
    }
  for (const cli::ParamFlag& f : cli::physics_flags()) {
    refuses("validate m.h5 --object x.xyz", f.flag, "nan");
    refuses("validate m.h5 --object x.xyz", f.flag, "-1e9");
    ++count;
  }
  EXPECT_GE(count, 30);
  refuses("compute x.xyz", "--friction", "inf");
  refuses("compute x.xyz", "--normal-cone", "nan");
  refuses("compute x.xyz", "--normal-cone", "91");
  // inf means "off" where the table allows it: parsing passes, the missing input is what fails.
  EXPECT_EQ(run_cli("compute x.xyz --max-friction-load inf", dir).code, 1);
}

// x,y,z options take exactly three finite numbers (a fourth was once dropped silently).
TEST(Cli, VectorOptionsTakeThreeNumbers) {
  test::TempDir dir;
  for (const char* option : {"--viewpoint", "--up"})
    for (const char* value : {"1,2,3,4", "1,2", "1,nan,2", "a,b,c", "1,2,3,"}) {
      const CliRun r = run_cli(std::string("compute x.xyz ") + option + " " + value, dir);
      EXPECT_EQ(r.code, 1) << option << " " << value;
      EXPECT_EQ(lines(r.err), 1) << r.err;
      EXPECT_NE(r.err.find(std::string(option) + ": expected x,y,z"), std::string::npos) << r.err;
    }
}

TEST(Cli, InputErrorsAreOneLineAndExitOne) {
  test::TempDir dir;
  CliRun r = run_cli("compute " + dir.file("missing.pcd") + " -q", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("missing.pcd"), std::string::npos) << r.err;

  const std::string box = write_box(dir);
  r = run_cli("compute " + box + " --gripper " + dir.file("nogripper.yaml") + " -q", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("nogripper.yaml"), std::string::npos) << r.err;

  const std::string bad_gripper = dir.write("bad.yaml", "name: x\nkind: parallel\nmax_aperture: abc\n");
  r = run_cli("compute " + box + " --gripper " + bad_gripper + " -q", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("bad.yaml"), std::string::npos) << r.err;

  r = run_cli("compute " + box + " --orientations 100 -q -o " + dir.file("m.h5"), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--orientations"), std::string::npos) << r.err;

  // An absurd grid is refused before anything is allocated.
  r = run_cli("compute " + box + " --resolution 1e-5 -q -o " + dir.file("m.h5"), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("exceeds the limit"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("m.h5")));

  // Output into a folder that does not exist: error, and nothing written.
  r = run_cli("compute " + box + " -q -o " + dir.file("nowhere/map.h5"), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("nowhere"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("nowhere")));

  const std::string not_a_map = dir.write("not-a-map.h5", "hello");
  r = run_cli("info " + not_a_map, dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("not-a-map.h5"), std::string::npos) << r.err;

  const std::string bad_contacts = dir.write("c.json", R"({"contacts": [{"position": [0,0,0]}]})");
  r = run_cli("quality " + bad_contacts, dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("c.json"), std::string::npos) << r.err;
}

TEST(Cli, ComputeInfoBestCompareEndToEnd) {
  test::TempDir dir;
  const std::string box = write_box(dir);
  const std::string surface = dir.file("surface.h5"), volume = dir.file("volume.h5");
  const std::string common = " --gripper " + kGripper + " --resolution 0.01 -q";
  CliRun r = run_cli("compute " + box + common + " -o " + surface, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("graspable"), std::string::npos);
  EXPECT_NE(r.out.find("(w,x,y,z)"), std::string::npos);  // the quaternion order is stated
  r = run_cli("compute " + box + common + " --method volume --threads 1 -o " + volume, dir);
  ASSERT_EQ(r.code, 0) << r.err;

  r = run_cli("info " + surface + " --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto info = nlohmann::json::parse(r.out);
  const auto counts = info["counts"];
  EXPECT_GT(counts["cells_graspable"].get<long>(), 0);
  EXPECT_LT(counts["cells_evaluated"].get<long>(), counts["cells_in_grid"].get<long>());
  long histogram_total = 0;
  for (const auto& b : info["grade_histogram"]) histogram_total += b.get<long>();
  EXPECT_EQ(histogram_total, counts["cells_graspable"].get<long>());
  // -k: the default that --help states is the one used (info 5, best 10).
  ASSERT_GE(counts["cells_graspable"].get<long>(), 10);
  EXPECT_EQ(info["best"].size(), 5u);
  EXPECT_NE(run_cli("info --help", dir).out.find("=5"), std::string::npos);
  EXPECT_NE(run_cli("best --help", dir).out.find("=10"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(run_cli("best " + surface + " --json", dir).out)["best"].size(), 10u);

  r = run_cli("best " + surface + " -k 3 --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto best = nlohmann::json::parse(r.out);
  EXPECT_EQ(best["quaternion_order"], "wxyz");
  ASSERT_EQ(best["best"].size(), 3u);
  double previous = 2;
  for (const auto& cell : best["best"]) {
    const double grade = cell["measures"]["grade"];
    EXPECT_LE(grade, previous);
    previous = grade;
    const auto q = cell["object_frame"]["quaternion_wxyz"];
    double norm = 0;
    for (const auto& c : q) norm += c.get<double>() * c.get<double>();
    EXPECT_NEAR(norm, 1.0, 1e-9);
    EXPECT_TRUE(cell["input_frame"].contains("position"));
  }

  r = run_cli("compare " + surface + " " + volume + " --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto cmp = nlohmann::json::parse(r.out);
  EXPECT_TRUE(cmp["shared_identical"].get<bool>());
  EXPECT_EQ(cmp["shared"], cmp["a_graspable"]);  // surface cells are all in the volume map
  EXPECT_GT(cmp["b_graspable"].get<long>(), cmp["a_graspable"].get<long>());
  EXPECT_GT(cmp["top10_recall"].get<double>(), 0.5);  // the best cells are found

  r = run_cli("compare " + surface + " " + surface, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("identical:             yes"), std::string::npos) << r.out;
}

TEST(Cli, AcceptanceAndMarginOptions) {
  test::TempDir dir;
  const std::string box = write_box(dir);
  const std::string common = "compute " + box + " --gripper " + kGripper + " --resolution 0.01 -q";
  // Out of range: usage errors naming the option.
  for (const char* bad : {" --min-support 1.5", " --min-support -0.1", " --max-centroid-distance -1",
                          " --collision-margin 0.2", " --orientations 96"}) {
    const CliRun r = run_cli(common + bad + " -o " + dir.file("bad.h5"), dir);
    EXPECT_NE(r.code, 0) << bad;
    EXPECT_EQ(lines(r.err), 1) << bad << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("bad.h5"))) << bad;
  }
  // Defaults, then every test off: the loose map holds the default one and more.
  ASSERT_EQ(run_cli(common + " -o " + dir.file("strict.h5"), dir).code, 0);
  const CliRun loose = run_cli(common +
                                   " --min-support 0 --max-centroid-distance 1 --keep-outside-friction-cone"
                                   " --collision-margin -0.001 --orientations 72 --json -o " +
                                   dir.file("loose.h5"),
                               dir);
  ASSERT_EQ(loose.code, 0) << loose.err;
  const CliRun strict_info = run_cli("info " + dir.file("strict.h5") + " --json", dir);
  const auto strict_counts = nlohmann::json::parse(strict_info.out)["counts"];
  const auto loose_counts = nlohmann::json::parse(loose.out)["counts"];
  EXPECT_GT(strict_counts["cells_graspable"].get<long>(), 0);
  EXPECT_GT(loose_counts["cells_graspable"].get<long>(), 2 * strict_counts["cells_graspable"].get<long>());
  // The settings are stored in the map.
  const GraspMap m = read_map(dir.file("loose.h5"));
  EXPECT_EQ(m.parameters.at("min_support"), 0.0);
  EXPECT_EQ(m.parameters.at("require_friction_cone"), 0.0);
  EXPECT_EQ(m.parameters.at("max_centroid_distance"), 1.0);
  EXPECT_EQ(m.parameters.at("collision_margin"), -0.001);
  EXPECT_EQ(m.grid.orientation_count, 72);
  EXPECT_EQ(read_map(dir.file("strict.h5")).grid.orientation_count, 88);
}

// Issue 14: NaN in any floating option is refused by the library's checks, reported with the flag.
TEST(Cli, NaNInEveryFloatingOptionIsRefusedNamingTheFlag) {
  test::TempDir dir;
  const std::string box = write_box(dir);
  const std::string map = dir.file("m.h5");
  for (const char* flag : {"--resolution",
                           "--mesh-spacing",
                           "--downsample",
                           "--approach-clearance",
                           "--friction",
                           "--compliance",
                           "--collision-margin",
                           "--min-support",
                           "--max-centroid-distance",
                           "--max-push",
                           "--max-friction-load",
                           "--mass",
                           "--density",
                           "--torsional-friction",
                           "--acceleration",
                           "--angular-acceleration",
                           "--grip-force",
                           "--normal-cone",
                           "--sample-spacing",
                           "--margin-factor"}) {
    const CliRun r = run_cli("compute " + box + " -q -o " + map + " " + flag + " nan", dir);
    EXPECT_NE(r.code, 0) << flag << ": " << r.err;  // 2 where the option's range is checked at parsing
    EXPECT_EQ(lines(r.err), 1) << flag << ": " << r.err;
    EXPECT_NE(r.err.find(std::string(flag) + ": must be"), std::string::npos) << flag << ": " << r.err;
    EXPECT_NE(r.err.find("must be"), std::string::npos) << flag << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(map)) << flag;
  }
  const std::string mesh = std::string(GRASPMAP_SOURCE_DIR) + "/examples/005_tomato_soup_can.obj";
  for (const char* flag : {"--distance", "--fx", "--fy", "--cx", "--cy"}) {
    const CliRun r = run_cli("scan " + mesh + " -o " + dir.file("v.pcd") + " " + flag + " nan", dir);
    EXPECT_NE(r.code, 0) << flag << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << flag << ": " << r.err;
  }
  ASSERT_EQ(run_cli("compute " + box + " -q --resolution 0.01 -o " + map, dir).code, 0);
  for (const char* flag : {"--mass", "--friction", "--force", "--close-speed", "--timestep", "--max-slip"}) {
    const CliRun r = run_cli("validate " + map + " -q --trials 1 --top-k 0 --top10-sample 0 -o " +
                                 dir.file("val") + " " + flag + " nan",
                             dir);
    EXPECT_NE(r.code, 0) << flag << ": " << r.err;
    EXPECT_NE(r.err.find(std::string(flag) + ": must be"), std::string::npos) << flag << ": " << r.err;
  }
}

// Issue 14: degenerate clouds are refused with the reason, a flat one warned about, and PCL's
// default viewpoint inside a complete object is ignored with a warning.
TEST(Cli, DegenerateCloudsAndAnInnerViewpointAreExplained) {
  test::TempDir dir;
  Cloud same;
  same.points.assign(2000, Eigen::Vector3d(0.1, 0.2, 0.3));
  same.normals.assign(2000, Eigen::Vector3d::UnitZ());
  CliRun r = run_cli("compute " + write_xyz(dir, "same.xyz", same) + " -q -o " + dir.file("m.h5"), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("same point"), std::string::npos) << r.err;
  Cloud mm = test::box_cloud({40, 50, 60}, 2.5);  // a box in millimetres
  r = run_cli("compute " + write_xyz(dir, "mm.xyz", mm) + " -q -o " + dir.file("m.h5"), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("millimetres"), std::string::npos) << r.err;
  Cloud plate;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) {
      plate.points.emplace_back(0.003 * i, 0.003 * j, 0.0);
      plate.normals.push_back(Eigen::Vector3d::UnitZ());
    }
  r = run_cli(
      "compute " + write_xyz(dir, "plate.xyz", plate) + " -q --resolution 0.01 -o " + dir.file("p.h5"), dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("graspmap: warning: " + dir.file("plate.xyz") + ": the points lie in a plane"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("the map has no graspable cell"), std::string::npos) << r.err;

  Cloud box = test::box_cloud({0.04, 0.05, 0.06}, 0.0025);  // centred at the origin
  box.normals.clear();
  write_pcd(box, dir.file("box.pcd"));  // VIEWPOINT 0 0 0 1 0 0 0, as PCL writes it
  r = run_cli("compute " + dir.file("box.pcd") + " -q --resolution 0.01 --json -o " + dir.file("b.h5"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("the viewpoint (0, 0, 0) lies inside the points' convex hull"), std::string::npos)
      << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["observation"], "complete");
  EXPECT_EQ(read_map(dir.file("b.h5")).parameters.at("viewpoint_ignored"), 1.0);
}

TEST(Cli, QualityPrintsEveryWrenchMeasure) {
  test::TempDir dir;
  // Three contacts at 120 degrees on a unit circle, normals toward the centre.
  const std::string file = dir.write("c.json", R"({"contacts": [
      {"position": [1, 0, 0], "normal": [-1, 0, 0]},
      {"position": [-0.5, 0.8660254037844386, 0], "normal": [0.5, -0.8660254037844386, 0]},
      {"position": [-0.5, -0.8660254037844386, 0], "normal": [0.5, 0.8660254037844386, 0]}],
      "friction": 0.5})");
  const CliRun r = run_cli("quality " + file, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* name :
       {"force_closure", "epsilon_l1", "epsilon_linf", "gws_volume_l1", "min_singular_value", "isotropy"})
    EXPECT_TRUE(j.contains(name)) << name;
  EXPECT_TRUE(j["force_closure"].get<bool>());
  EXPECT_GT(j["epsilon_l1"].get<double>(), 0.0);
}

}  // namespace
}  // namespace graspmap

namespace graspmap {
namespace {

TEST(Cli, ScanMakesPartialCloudsThatComputeMaps) {
  test::TempDir dir;
  const std::string mesh = std::string(GRASPMAP_SOURCE_DIR) + "/examples/005_tomato_soup_can.obj";
  CliRun r = run_cli("scan " + mesh + " --direction 1,0,0 --distance 0.6 -o " + dir.file("view.pcd"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Cloud view = read_cloud(dir.file("view.pcd"));
  ASSERT_GT(view.points.size(), 1000u);
  ASSERT_TRUE(view.viewpoint.has_value());
  EXPECT_NEAR(view.viewpoint->x(), 0.6, 0.01);                // the camera sits on +x, 0.6 m from the centre
  for (const auto& p : view.points) EXPECT_GT(p.x(), -0.01);  // only the +x side is seen
  r = run_cli("compute " + dir.file("view.pcd") + " --resolution 0.01 -q -o " + dir.file("view.h5"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("graspable"), std::string::npos);

  r = run_cli("scan " + mesh + " --views 2 --no-noise -o " + dir.file("v.pcd"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir.file("v-000.pcd")));
  EXPECT_TRUE(std::filesystem::exists(dir.file("v-001.pcd")));

  r = run_cli("scan " + mesh + " --fx -1 -o " + dir.file("bad.pcd"), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("fx"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.pcd")));
}

TEST(Cli, MapWhoseGridOverflowsIsRefusedByEveryCommand) {
  // dims 2097152 x 2097152 x 4194304 (2^64 voxels): the counts wrapped to 0, compute --reference
  // crashed in the surface scan, --method volume wrote a map of 0 cells.
  test::TempDir dir;
  const std::string map = test::overflow_map(dir), box = write_box(dir), out = dir.file("out.h5");
  const std::string reference =
      "compute " + box + " --gripper " + kGripper + " -q -o " + out + " --reference " + map;
  for (const std::string& args : {"info " + map, "info " + map + " --json", "best " + map,
                                  "compare " + map + " " + map, reference, reference + " --method volume"}) {
    const CliRun r = run_cli(args, dir);
    EXPECT_EQ(r.code, 1) << args;
    EXPECT_EQ(lines(r.err), 1) << args << ": " << r.err;
    const std::string message = map + ": attribute 'dims' on '/grid': 2097152 x 2097152 x 4194304";
    const bool json = args.find("--json") != std::string::npos;  // the error as a JSON object
    EXPECT_EQ(r.err.rfind(json ? "{\"error\":{\"exit_code\":1,\"kind\":\"error\",\"message\":\"" + message
                               : "graspmap: error: " + message,
                          0),
              0u)
        << args << ": " << r.err;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  }
}

TEST(Cli, CompareAgainstAMapWithoutCellsHasNoRecall) {
  test::TempDir dir;
  const std::string a = dir.file("a.h5"), b = dir.file("empty.h5");
  write_map(test::sample_map(6), a);
  write_map(test::sample_map(0), b);
  CliRun r = run_cli("compare " + a + " " + b, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("recall of B's graspable cells in A: undefined (B has no graspable cells)\n"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("1.0000"), std::string::npos) << r.out;
  r = run_cli("compare " + a + " " + b + " --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto cmp = nlohmann::json::parse(r.out);
  EXPECT_EQ(cmp["b_graspable"], 0);
  for (const char* key : {"recall", "weighted_recall", "top10_recall"})
    EXPECT_TRUE(cmp[key].is_null()) << key;
}

}  // namespace
}  // namespace graspmap
