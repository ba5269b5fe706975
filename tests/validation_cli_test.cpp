// graspmap validate end to end through the command line, with the real MuJoCo trial: usage and
// input errors, outputs identical for any thread count, and the three kinds of collision geometry.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analytic_shapes.hpp"
#include "cli_runner.hpp"
#include "graspmap/map.hpp"
#include "graspmap/map_io.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

using test::CliRun;
using test::lines;
using test::run_cli;
using test::slurp;
using test::write_xyz;

std::string fmt_vertex(int i) {
  const double x = (i & 4) ? 0.02 : -0.02, y = (i & 2) ? 0.025 : -0.025, z = (i & 1) ? 0.03 : -0.03;
  std::ostringstream s;
  s << "v " << x << ' ' << y << ' ' << z << '\n';
  return s.str();
}

// A 40 x 50 x 60 mm box: the cloud ("x y z nx ny nz") and its one convex hull (OBJ) in hulls/.
struct BoxFiles {
  std::string cloud, hulls, map;
};
BoxFiles write_box_files(const test::TempDir& dir) {
  BoxFiles f;
  f.cloud = write_xyz(dir, "box.xyz", test::box_cloud({0.04, 0.05, 0.06}, 0.0025));
  std::filesystem::create_directory(dir.file("hulls"));
  std::string obj;
  for (int i = 0; i < 8; ++i) obj += fmt_vertex(i);
  obj +=
      "f 1 3 4\nf 1 4 2\nf 5 6 8\nf 5 8 7\nf 1 2 6\nf 1 6 5\nf 3 7 8\nf 3 8 4\nf 1 5 7\nf 1 7 3\nf 2 4 8\nf "
      "2 8 6\n";
  dir.write("hulls/box.obj", obj);
  f.hulls = dir.file("hulls");
  f.map = dir.file("box.h5");
  return f;
}

TEST(ValidationCli, HelpAndUsageErrors) {
  test::TempDir dir;
  CliRun r = run_cli("validate --help", dir);
  EXPECT_EQ(r.code, 0);
  for (const char* opt :
       {"--object", "--collision", "--trials", "--top-k", "--seed", "--record", "--shake-rotation",
        "--no-table", "--cloud-model", "--concavity", "--close-speed", "--table-friction"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
  EXPECT_EQ(run_cli("validate", dir).code, 2);  // MAP is required
  r = run_cli("validate m.h5 --trials -3", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_EQ(run_cli("validate m.h5 --mass 0", dir).code, 2);
}

TEST(ValidationCli, BadInputsAreOneLineAndExitOne) {
  test::TempDir dir;
  const BoxFiles box = write_box_files(dir);
  CliRun r = run_cli("validate " + dir.file("missing.h5") + " --object " + box.cloud + " -q", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("missing.h5"), std::string::npos) << r.err;

  r = run_cli("validate " + dir.write("not-a-map.h5", "hello") + " --object " + box.cloud + " -q", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("not-a-map.h5"), std::string::npos) << r.err;

  ASSERT_EQ(run_cli("compute " + box.cloud + " --gripper " + test::shipped_gripper("robotiq-2f85") +
                        " --resolution 0.01 -q -o " + box.map,
                    dir)
                .code,
            0);
  r = run_cli("validate " + box.map + " --object " + dir.file("nothing.xyz") + " -q -o " + dir.file("out"),
              dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("nothing.xyz"), std::string::npos) << r.err;

  r = run_cli("validate " + box.map + " --object " + box.cloud + " --collision " + dir.file("nohulls") +
                  " -q -o " + dir.file("out"),
              dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("nohulls"), std::string::npos) << r.err;

  r = run_cli("validate " + box.map + " --object " + box.cloud + " --collision " + box.hulls +
                  " --trials 2 --top-k 0 --top10-sample 0 --record-trial 5 -q -o " + dir.file("out"),
              dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("--record-trial"), std::string::npos) << r.err;

  // a map without graspable cells
  GraspMap empty = read_map(box.map);
  empty.cells.clear();
  empty.counts.cells_graspable = 0;
  write_map(empty, dir.file("empty.h5"));
  r = run_cli("validate " + dir.file("empty.h5") + " --object " + box.cloud + " -q -o " + dir.file("out"),
              dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("no graspable cells"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("empty.h5"), std::string::npos) << r.err;
}

TEST(ValidationCli, EndToEndOnABoxAnyThreadCount) {
  test::TempDir dir;
  const BoxFiles box = write_box_files(dir);
  ASSERT_EQ(run_cli("compute " + box.cloud + " --gripper " + test::shipped_gripper("robotiq-2f85") +
                        " --resolution 0.01 -q -o " + box.map,
                    dir)
                .code,
            0);
  const std::string common = "validate " + box.map + " --object " + box.cloud + " --collision " + box.hulls +
                             " --trials 6 --top-k 2 --top10-sample 3 --seed 3 -q";
  CliRun r = run_cli(common + " --threads 1 --record-trial 1 -o " + dir.file("out1"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // no warnings: same object file and the map's gripper
  EXPECT_NE(r.out.find("success rate"), std::string::npos) << r.out;
  EXPECT_EQ(
      test::TempDir::entries_of(dir.file("out1")),
      (std::vector<std::string>{"records", "report.html", "summary.json", "trials.csv", "trials.json"}));
  EXPECT_EQ(test::TempDir::entries_of(dir.file("out1/records")), std::vector<std::string>{"trial_1.json"});
  const auto summary = nlohmann::json::parse(slurp(dir.file("out1/summary.json")));
  EXPECT_EQ(summary["trials"], 11);
  EXPECT_EQ(summary["stratified"]["trials"], 6);
  EXPECT_EQ(summary["top_k"]["trials"], 2);
  EXPECT_EQ(summary["top10_sample"]["trials"], 3);
  // The top 10 % estimate: the 2 top-k cells are a census, the 3 samples stand for the rest.
  const auto& top = summary["top10_percent"];
  EXPECT_EQ(top["trials"], 5);
  const double cells = top["map_cells"].get<double>();
  ASSERT_GE(cells, 5.0);
  // Recompute the estimate from the trials themselves.
  const auto trials_json = nlohmann::json::parse(slurp(dir.file("out1/trials.json")))["trials"];
  double census = 0, sample = 0;
  int census_n = 0;
  for (const auto& t : trials_json) {
    if (t["source"] == "top10_sample") sample += t["success"].get<bool>();
    if (t["source"] == "top_k") census += t["success"].get<bool>(), ++census_n;
  }
  ASSERT_EQ(census_n, 2);  // both top-k cells lie in the top 10 % of this map
  EXPECT_NEAR(top["success_rate_estimate"].get<double>(), (census + (cells - 2) * sample / 3) / cells, 1e-12);
  for (const char* key : {"feasible", "successes", "success_rate", "auc", "deciles", "top10_percent", "top_k",
                          "wall_time_s", "trials_per_second", "parameters", "geometry", "warnings"})
    EXPECT_TRUE(summary.contains(key)) << key;
  EXPECT_GT(summary["trials_per_second"].get<double>(), 0);
  EXPECT_EQ(summary["parameters"]["physics"]["friction"], 0.5);  // the map's friction
  EXPECT_EQ(summary["parameters"]["seed"], 3);
  EXPECT_NE(summary["geometry"].get<std::string>().find("(1 piece)"), std::string::npos);
  EXPECT_TRUE(summary["warnings"].empty());
  // the real physics: on a box, the map's best cells (antipodal on flat faces) hold
  EXPECT_GE(summary["top_k"]["successes"].get<int>(), 1) << summary.dump(1);
  const auto record = nlohmann::json::parse(slurp(dir.file("out1/records/trial_1.json")));
  EXPECT_GT(record["samples"].size(), 0u);

  // Two threads, the --json summary on stdout, a modified object file and another gripper's
  // YAML path (the same gripper): identical trials, one hash warning.
  std::string edited = slurp(box.cloud);
  edited += "0 0 0.03 0 0 1\n";
  const std::string copy = dir.write("box-edited.xyz", edited);
  r = run_cli("validate " + box.map + " --object " + copy + " --collision " + box.hulls +
                  " --trials 6 --top-k 2 --top10-sample 3 --seed 3 -q --json --threads 2 --gripper " +
                  test::shipped_gripper("robotiq-2f85") + " -o " + dir.file("out2"),
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("warning"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("input hash"), std::string::npos) << r.err;
  const auto printed = nlohmann::json::parse(r.out);
  EXPECT_EQ(printed["trials"], 11);
  EXPECT_EQ(printed["warnings"].size(), 1u);
  EXPECT_EQ(slurp(dir.file("out1/trials.csv")), slurp(dir.file("out2/trials.csv")));
  EXPECT_EQ(slurp(dir.file("out1/trials.json")), slurp(dir.file("out2/trials.json")));

  // Another gripper than the map's: a warning (and it runs).
  r = run_cli("validate " + box.map + " --object " + box.cloud + " --collision " + box.hulls +
                  " --trials 1 --top-k 0 --top10-sample 0 -q --gripper franka-hand -o " + dir.file("out3"),
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("differs from the gripper the map was built with"), std::string::npos) << r.err;
}

TEST(ValidationCli, SpheresWithoutCollisionHulls) {
  test::TempDir dir;
  const BoxFiles box = write_box_files(dir);
  ASSERT_EQ(run_cli("compute " + box.cloud + " --gripper " + test::shipped_gripper("robotiq-2f85") +
                        " --resolution 0.01 -q -o " + box.map,
                    dir)
                .code,
            0);
  // --object defaults to the map's input file (it still exists)
  CliRun r = run_cli(
      "validate " + box.map +
          " --trials 2 --top-k 1 --top10-sample 0 -q --cloud-model spheres --sphere-radius 0.005 -o " +
          dir.file("out"),
      dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(slurp(dir.file("out/summary.json")));
  EXPECT_EQ(summary["trials"], 3);
  EXPECT_NE(summary["geometry"].get<std::string>().find("spheres"), std::string::npos) << summary["geometry"];
  EXPECT_EQ(summary["parameters"]["physics"]["sphere_radius"], 0.005);
  EXPECT_EQ(summary["object"], box.cloud);
}

TEST(ValidationCli, ConvexPiecesByDefaultTableStateAndTheGrippersDrive) {
  test::TempDir dir;
  const BoxFiles box = write_box_files(dir);
  ASSERT_EQ(run_cli("compute " + box.cloud + " --gripper " + test::shipped_gripper("robotiq-2f85") +
                        " --resolution 0.01 -q -o " + box.map,
                    dir)
                .code,
            0);
  const std::string common = "validate " + box.map + " --trials 4 --top-k 2 --top10-sample 0 --seed 2 -q";
  CliRun r = run_cli(common + " -o " + dir.file("default"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto summary = nlohmann::json::parse(slurp(dir.file("default/summary.json")));
  EXPECT_NE(summary["geometry"].get<std::string>().find("convex pieces"), std::string::npos)
      << summary["geometry"];
  // The box stands on its lowest point (compute's automatic support): the trials rest it there.
  EXPECT_EQ(summary["table"]["used"], true);
  EXPECT_EQ(summary["table"]["note"], "the map's support plane");
  EXPECT_EQ(summary["table"]["normal"], nlohmann::json({0.0, 0.0, 1.0}));
  EXPECT_EQ(summary["outcomes"]["table_collision"], 0);  // the map keeps no cell through it
  // A map without a support: free-floating, and the summary says so.
  ASSERT_EQ(run_cli("compute " + box.cloud + " --gripper " + test::shipped_gripper("robotiq-2f85") +
                        " --resolution 0.01 --support none -q -o " + dir.file("free.h5"),
                    dir)
                .code,
            0);
  r = run_cli("validate " + dir.file("free.h5") + " --trials 4 --top-k 2 --top10-sample 0 --seed 2 -q -o " +
                  dir.file("free"),
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // a map without a support plane is no warning, only a note
  const auto free_summary = nlohmann::json::parse(slurp(dir.file("free/summary.json")));
  EXPECT_EQ(free_summary["table"]["used"], false);
  EXPECT_EQ(free_summary["table"]["note"], "the map has no support plane");
  EXPECT_TRUE(free_summary["table"]["normal"].is_null());
  EXPECT_NE(slurp(dir.file("free/report.html")).find("none: the map has no support plane"),
            std::string::npos);
  // The drive of the map's gripper (robotiq-2f85.yaml: force 235 N, close_speed 0.15 m/s), as used.
  EXPECT_EQ(summary["parameters"]["physics"]["finger_force"], 235.0);
  EXPECT_EQ(summary["parameters"]["physics"]["close_speed"], 0.15);
  EXPECT_GE(summary["top_k"]["successes"].get<int>(), 1) << summary.dump(1);

  // --no-table: free-floating trials, noted as asked for; --force overrides the gripper.
  r = run_cli(common + " --no-table -o " + dir.file("no_table"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto no_table = nlohmann::json::parse(slurp(dir.file("no_table/summary.json")));
  EXPECT_EQ(no_table["table"]["used"], false);
  EXPECT_EQ(no_table["table"]["note"], "--no-table");
  r = run_cli(common + " --force 50 --close-speed 0.08 --json -o " + dir.file("force"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto forced = nlohmann::json::parse(r.out);
  EXPECT_EQ(forced["parameters"]["physics"]["finger_force"], 50.0);
  EXPECT_EQ(forced["parameters"]["physics"]["close_speed"], 0.08);
  EXPECT_EQ(run_cli(common + " --cloud-model bumps -o " + dir.file("bad"), dir).code, 2);
}

TEST(ValidationCli, ConvexHullOfTheObjectMeshEqualsTheSameHullGivenAsAFolder) {
  test::TempDir dir;
  const BoxFiles box = write_box_files(dir);
  const std::string mesh = box.hulls + "/box.obj";
  ASSERT_EQ(run_cli("compute " + mesh + " --gripper " + test::shipped_gripper("robotiq-2f85") +
                        " --resolution 0.01 -q -o " + box.map,
                    dir)
                .code,
            0);
  const std::string common = "validate " + box.map + " --object " + mesh + " --trials 6 --top-k 2 -q";
  CliRun r = run_cli(common + " --collision-hull-of-object -o " + dir.file("hull"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(run_cli(common + " --collision " + box.hulls + " -o " + dir.file("folder"), dir).code, 0);
  const auto summary = nlohmann::json::parse(slurp(dir.file("hull/summary.json")));
  EXPECT_NE(summary["geometry"].get<std::string>().find("convex hull of the mesh"), std::string::npos)
      << summary["geometry"];
  EXPECT_NE(summary["geometry"].get<std::string>().find("8 vertices"), std::string::npos)
      << summary["geometry"];
  EXPECT_EQ(slurp(dir.file("hull/trials.csv")), slurp(dir.file("folder/trials.csv")));
  // A cloud has no vertices to take the hull of: one line naming the file; both options: usage.
  r = run_cli("validate " + box.map + " --object " + box.cloud + " --collision-hull-of-object -q -o " +
                  dir.file("out"),
              dir);
  EXPECT_EQ(r.code, 1);  // (after the warning that box.xyz is not the map's input file)
  EXPECT_NE(r.err.find("error: " + box.cloud + ": not a mesh"), std::string::npos) << r.err;
  EXPECT_EQ(run_cli(common + " --collision-hull-of-object --collision " + box.hulls, dir).code, 2);
}

}  // namespace
}  // namespace graspmap
