// The command line's files and messages (issue 14, items 2, 6 and 7): outputs checked before the
// work and never an input, links written through, modes kept; readable usage errors; the
// millimetre hint; the source named once.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <utility>

#include "analytic_shapes.hpp"
#include "cli_runner.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;
using test::CliRun;
using test::lines;
using test::run_cli;
using test::slurp;

const std::string kCompute = " --gripper " + std::string(GRASPMAP_SOURCE_DIR) +
                             "/grippers/robotiq-2f85.yaml --resolution 0.01 --orientations 72 -q";

/// A 40 x 50 x 60 mm box with exact normals, lengths scaled by `scale` (1000: millimetres).
std::string write_box(const test::TempDir& dir, const std::string& name, double scale = 1) {
  Cloud box = test::box_cloud({0.04, 0.05, 0.06}, 0.0025);
  for (Eigen::Vector3d& p : box.points) p *= scale;
  return test::write_xyz(dir, name, box);
}

/// One line on stderr naming `part`, exit status 1.
void expect_one_line_error(const CliRun& r, const std::string& part) {
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
}

TEST(CliFiles, OutputThatIsAnInputIsRefused) {
  test::TempDir dir;
  const std::string box = write_box(dir, "box.xyz");
  const std::string before = slurp(box);
  expect_one_line_error(run_cli("compute " + box + kCompute + " -o " + box, dir),
                        box + ": cannot write: it is the input file '" + box + "'");
  fs::create_symlink(box, dir.file("alias.h5"));
  expect_one_line_error(run_cli("compute " + box + kCompute + " -o " + dir.file("alias.h5"), dir),
                        "it is the input file");
  const std::string gripper = dir.write("g.yaml", slurp(test::shipped_gripper("robotiq-2f85")));
  expect_one_line_error(run_cli("compute " + box + " --gripper " + gripper + " -q -o " + gripper, dir),
                        "it is the input file '" + gripper + "'");
  EXPECT_EQ(slurp(box), before);
  EXPECT_TRUE(fs::is_symlink(dir.file("alias.h5")));

  const std::string mesh = dir.write(
      "cube.obj", "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv 0 0 0.05\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  const std::string mesh_before = slurp(mesh);
  expect_one_line_error(run_cli("scan " + mesh + " -o " + mesh, dir), "it is the input file");
  EXPECT_EQ(slurp(mesh), mesh_before);
}

TEST(CliFiles, OutputIsCheckedBeforeTheWork) {
  test::TempDir dir;
  // The input does not exist either: the output's folder is what the command reports, so it was
  // checked first (before the issue it was reported after the whole compute).
  CliRun r =
      run_cli("compute " + dir.file("missing.xyz") + kCompute + " -o " + dir.file("missing_dir/map.h5"), dir);
  expect_one_line_error(r, dir.file("missing_dir/map.h5") + ": cannot write: folder");
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  const std::string fifo = dir.file("out.h5");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  expect_one_line_error(run_cli("compute " + dir.file("missing.xyz") + kCompute + " -o " + fifo, dir),
                        "it is a FIFO (named pipe), not a regular file (refusing to replace it)");
  EXPECT_TRUE(fs::is_fifo(fifo));
}

TEST(CliFiles, ValidateChecksItsOutputsBeforeTheTrials) {
  test::TempDir dir;
  const std::string box = write_box(dir, "box.xyz"), map = dir.file("box.h5");
  ASSERT_EQ(run_cli("compute " + box + kCompute + " -o " + map, dir).code, 0);
  fs::create_directory(dir.file("out"));
  const std::string report = dir.file("out/report.html");
  ASSERT_EQ(::mkfifo(report.c_str(), 0644), 0);
  expect_one_line_error(run_cli("validate " + map + " -q -o " + dir.file("out"), dir),
                        report + ": cannot write: it is a FIFO (named pipe), not a regular file");
  EXPECT_EQ(test::TempDir::entries_of(dir.file("out")), std::vector<std::string>{"report.html"});
  expect_one_line_error(run_cli("validate " + map + " -q -o " + map, dir), "cannot create the output folder");
}

TEST(CliFiles, SignalEndsTheCommandWithThatSignal) {
  // The CLI's handlers remove temporaries, then re-raise: the exit status stays the signal's.
  test::TempDir dir;
  const std::string box = write_box(dir, "box.xyz"), out = dir.file("slow.h5");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::freopen("/dev/null", "w", stdout);
    ::freopen("/dev/null", "w", stderr);
    ::execl(GRASPMAP_CLI, GRASPMAP_CLI, "compute", box.c_str(), "--resolution", "0.002", "--orientations",
            "600", "--threads", "1", "-q", "-o", out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::usleep(1500 * 1000);
  ::kill(child, SIGTERM);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  if (WIFEXITED(status))
    GTEST_SKIP() << "the compute ended (status " << WEXITSTATUS(status) << ") before the signal";
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "status " << status;
  EXPECT_EQ(test::TempDir::entries_of(dir.path()), std::vector<std::string>{"box.xyz"});
}

TEST(CliFiles, LinkIsWrittenThroughAndModeKept) {
  test::TempDir dir;
  const std::string box = write_box(dir, "box.xyz");
  const std::string real = dir.write("real.h5", "placeholder");
  ASSERT_EQ(::chmod(real.c_str(), 0600), 0);
  fs::create_symlink("real.h5", dir.file("link.h5"));
  const CliRun r = run_cli("compute " + box + kCompute + " -o " + dir.file("link.h5"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir.file("link.h5")));
  EXPECT_NE(slurp(real), "placeholder");
  struct stat st {};
  ASSERT_EQ(::stat(real.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  EXPECT_EQ(run_cli("info " + dir.file("link.h5"), dir).code, 0);
}

TEST(CliFiles, InputThatIsAFolderIsOneLine) {
  test::TempDir dir;
  fs::create_directory(dir.file("cloud.pcd"));
  expect_one_line_error(
      run_cli("compute " + dir.file("cloud.pcd") + kCompute + " -o " + dir.file("m.h5"), dir),
      "cloud.pcd': it is a folder, not a regular file");
  fs::create_directory(dir.file("c.json"));
  expect_one_line_error(run_cli("quality " + dir.file("c.json"), dir), "it is a folder, not a regular file");
}

TEST(CliMessages, UsageErrorsAreReadable) {
  // The options outside the field tables were CLI::NonNegativeNumber / PositiveNumber: CLI11
  // printed their DBL_MAX bound in 309 digits and let NaN through.
  test::TempDir dir;
  const std::pair<const char*, const char*> kChecks[] = {
      {"compute x.xyz --downsample -1", "--downsample: must be >= 0, got -1"},
      {"compute x.xyz --mesh-spacing -0.5", "--mesh-spacing: must be >= 0, got -0.5"},
      {"compute x.xyz --downsample nan", "--downsample: must be >= 0, got nan"},
      {"validate m.h5 --friction -1", "--friction: must be >= 0, got -1"},
      {"validate m.h5 --mass 0", "--mass: must be > 0, got 0"},
      {"validate m.h5 --record-trial -2", "--record-trial: must be >= 0, got -2"},
      {"scan m.obj --distance -1", "--distance: must be > 0, got -1"},
      {"compute x.xyz --friction -1", "--friction: must be within [0, 100], got -1"}};
  CliRun r;
  for (const auto& [args, message] : kChecks) {
    r = run_cli(args, dir);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
    EXPECT_LT(r.err.size(), 200u) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
  }
  r = run_cli("comptue x.xyz", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown subcommand 'comptue' (subcommands: compute, info, best, compare"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(run_cli("", dir).err.find("A subcommand is required"), std::string::npos);
}

TEST(CliMessages, MillimetreCloudIsNamedWithAUnitsHint) {
  test::TempDir dir;
  // The object model refuses an extent over ObjectParams::max_extent (10 m) before any grid is made.
  const std::string box = write_box(dir, "box_mm.xyz", 1000);
  CliRun r = run_cli("compute " + box + kCompute + " -o " + dir.file("m.h5"), dir);
  expect_one_line_error(r, box + ": the points span 60 m");
  EXPECT_NE(r.err.find("is the file in millimetres?"), std::string::npos) << r.err;
  // Below it, a grid over the limit still names the file and the object's size.
  const std::string big = write_box(dir, "box_big.xyz", 150);
  r = run_cli("compute " + big + kCompute + " -o " + dir.file("m.h5"), dir);
  expect_one_line_error(r, big + ": grid of ");
  EXPECT_NE(r.err.find("exceeds the limit"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the object is 9 m across"), std::string::npos) << r.err;
}

TEST(CliMessages, TooFewPointsNamesTheFileOnce) {
  test::TempDir dir;
  const std::string few =
      dir.write("few.xyz", "0 0 0 0 0 1\n0.01 0 0 0 0 1\n0 0.01 0 0 0 1\n0 0 0.01 1 0 0\n");
  const CliRun r = run_cli("compute " + few + kCompute + " -o " + dir.file("m.h5"), dir);
  expect_one_line_error(r, few + ": too few points");
  EXPECT_EQ(r.err.find(few), r.err.rfind(few)) << r.err;
}

}  // namespace
}  // namespace graspmap
