// `mpirun -np 2 graspmap design` (docs/design.md, "Scale-out"): the summary of two ranks is the
// summary of one process (but the timing fields), a rerun after deleting one map computes only
// that map, and an error is reported once with a non-zero exit. Skipped when graspmap was built
// without MPI or mpirun is not installed.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>

#include "design_files.hpp"

namespace graspmap::test {
namespace {

namespace fs = std::filesystem;

const char* kMpirun = "mpirun --allow-run-as-root --oversubscribe -np 2";

#define SKIP_WITHOUT_MPI()                                                                    \
  do {                                                                                        \
    if (!GRASPMAP_HAS_MPI) GTEST_SKIP() << "graspmap was built without MPI (libopenmpi-dev)"; \
    if (std::system("command -v mpirun >/dev/null 2>&1") != 0)                                \
      GTEST_SKIP() << "mpirun not found (openmpi-bin)";                                       \
  } while (false)

/// The summary text with its timing fields blanked: the CSV's `seconds` column, the JSON's
/// "seconds" values.
std::string without_seconds(const std::string& text) {
  static const std::regex json("\"seconds\": [0-9.e+-]+");
  std::string s = std::regex_replace(text, json, "\"seconds\": _");
  // CSV: object rows carry `map,seconds,error` as "maps/<key>.h5,<seconds>,"
  static const std::regex csv("(maps/[0-9a-f]{16}\\.h5),[0-9.e+-]+,");
  return std::regex_replace(s, csv, "$1,_,");
}

std::string status_of(const std::string& csv, const std::string& object, const std::string& design) {
  const std::regex row("object," + design + "," + object + ",([a-z]+),");
  std::smatch m;
  return std::regex_search(csv, m, row) ? m[1].str() : "";
}

TEST(DesignMpi, TwoRanksWriteTheSummaryOfOneProcess) {
  SKIP_WITHOUT_MPI();
  TempDir dir;
  const std::string design = write_design_file(dir);
  const CliRun one = run_cli("design " + design + " -o " + dir.file("one") + " -q", dir);
  ASSERT_EQ(one.code, 0) << one.err;
  // One process with the design file's 2 threads, two ranks with one each (mpirun binds each to a core).
  const CliRun two = run_cli("design " + design + " -o " + dir.file("two") + " -q --threads 1", dir, kMpirun);
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_EQ(two.err, "");
  // Printed once (by rank 0), with every rank's maps.
  EXPECT_EQ(two.out, std::regex_replace(one.out, std::regex("one/summary"), "two/summary"));
  EXPECT_NE(two.out.find("2 designs x 2 objects: 4 maps computed, 0 reused, 0 failed"), std::string::npos)
      << two.out;
  for (const char* file : {"summary.csv", "summary.json"}) {
    const std::string a = slurp(dir.file(std::string("one/") + file));
    const std::string b = slurp(dir.file(std::string("two/") + file));
    ASSERT_FALSE(a.empty()) << file;
    EXPECT_EQ(without_seconds(b), without_seconds(a)) << file;
    EXPECT_NE(without_seconds(a), a) << file << ": the timing fields were not found";
  }
  EXPECT_EQ(TempDir::entries_of(fs::path(dir.file("two")) / "maps"),
            TempDir::entries_of(fs::path(dir.file("one")) / "maps"));
}

TEST(DesignMpi, ARerunOfTwoRanksComputesOnlyTheDeletedMap) {
  SKIP_WITHOUT_MPI();
  TempDir dir;
  const std::string design = write_design_file(dir);
  const std::string out = dir.file("out");
  const CliRun first = run_cli("design " + design + " -o " + out + " -q --threads 1", dir, kMpirun);
  ASSERT_EQ(first.code, 0) << first.err;
  const std::string csv = slurp(out + "/summary.csv");
  std::smatch m;
  const std::regex row(
      "object,robotiq-2f85 max_aperture=0.085,objects/cylinder.xyz,computed,[^\\n]*(maps/"
      "[0-9a-f]{16}\\.h5)");
  ASSERT_TRUE(std::regex_search(csv, m, row)) << csv;
  ASSERT_TRUE(fs::remove(out + "/" + m[1].str()));

  const CliRun again = run_cli("design " + design + " -o " + out + " -q --threads 1", dir, kMpirun);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("1 maps computed, 3 reused, 0 failed"), std::string::npos) << again.out;
  const std::string rerun = slurp(out + "/summary.csv");
  EXPECT_EQ(status_of(rerun, "objects/cylinder.xyz", "robotiq-2f85 max_aperture=0.085"), "computed") << rerun;
  EXPECT_EQ(status_of(rerun, "objects/cylinder.xyz", "robotiq-2f85 max_aperture=0.07"), "reused") << rerun;
  EXPECT_EQ(status_of(rerun, "objects/box.xyz", "robotiq-2f85 max_aperture=0.085"), "reused") << rerun;
  EXPECT_EQ(status_of(rerun, "objects/box.xyz", "robotiq-2f85 max_aperture=0.07"), "reused") << rerun;
  // The metrics of the recomputed and the reused maps are those of the first run.
  const std::regex status(",(computed|reused),");
  EXPECT_EQ(std::regex_replace(without_seconds(rerun), status, ",_,"),
            std::regex_replace(without_seconds(csv), status, ",_,"));
}

TEST(DesignMpi, AnErrorIsReportedOnceWithANonZeroExit) {
  SKIP_WITHOUT_MPI();
  TempDir dir;
  write_design_objects(dir);
  const std::string design =
      dir.write("bad.yaml", "base: robotiq-2f85\nsweep:\n  max_aperture: []\nobjects: [objects/box.xyz]\n");
  const CliRun r = run_cli("design " + design + " -o " + dir.file("out"), dir, kMpirun);
  EXPECT_NE(r.code, 0);
  const std::string line = "bad.yaml: field 'sweep.max_aperture': empty sweep";
  const std::size_t at = r.err.find(line);
  ASSERT_NE(at, std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(line, at + 1), std::string::npos) << "reported by more than one rank:\n" << r.err;
  EXPECT_FALSE(fs::exists(dir.file("out")));
}

}  // namespace
}  // namespace graspmap::test
