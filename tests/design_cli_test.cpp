// `graspmap design` (docs/design.md, docs/cli.md): a study end to end, the cached rerun, --json,
// and a bad design file that fails before any map with one line naming the field.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "design_files.hpp"

namespace graspmap::test {
namespace {

namespace fs = std::filesystem;

TEST(DesignCli, RunsTheStudyThenReusesEveryMap) {
  TempDir dir;
  const std::string design = write_design_file(dir);
  const std::string out = dir.file("out");
  const CliRun first = run_cli("design " + design + " -o " + out + " -q", dir);
  ASSERT_EQ(first.code, 0) << first.err;
  EXPECT_EQ(first.err, "");
  EXPECT_NE(first.out.find("2 designs x 2 objects: 4 maps computed, 0 reused, 0 failed"), std::string::npos)
      << first.out;
  EXPECT_NE(first.out.find("robotiq-2f85 max_aperture=0.07"), std::string::npos) << first.out;
  EXPECT_EQ(TempDir::entries_of(fs::path(out) / "maps").size(), 4u);
  const std::string csv = slurp(out + "/summary.csv");
  EXPECT_EQ(lines(csv), 1 + 2 * 3) << csv;

  const CliRun second = run_cli("design " + design + " -o " + out + " --json", dir);
  ASSERT_EQ(second.code, 0) << second.err;
  EXPECT_NE(second.out.find("\"jobs\": {\"total\": 4, \"computed\": 0, \"reused\": 4, \"failed\": 0}"),
            std::string::npos)
      << second.out;
  EXPECT_EQ(second.out, slurp(out + "/summary.json"));
}

TEST(DesignCli, ABadDesignFileFailsBeforeAnyMap) {
  TempDir dir;
  write_design_objects(dir);
  const std::string design =
      dir.write("bad.yaml", "base: robotiq-2f85\nsweep:\n  max_aperture: []\nobjects: [objects/box.xyz]\n");
  const std::string out = dir.file("out");
  const CliRun r = run_cli("design " + design + " -o " + out, dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("bad.yaml: field 'sweep.max_aperture': empty sweep"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  const CliRun missing = run_cli("design " + dir.file("none.yaml") + " -o " + out + " --json", dir);
  EXPECT_EQ(missing.code, 1);
  EXPECT_EQ(lines(missing.err), 1) << missing.err;
  EXPECT_NE(missing.err.find("none.yaml"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace graspmap::test
