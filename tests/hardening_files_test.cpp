// Files in and out (issue 14, items 2, 3, 6 and 7): the output policy of AtomicFile, temporaries
// removed on signals and swept after a kill, inputs that are not regular files, declared sizes
// larger than the file, and a map compressed with a filter the HDF5 library lacks.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

#include "cli_runner.hpp"
#include "graspmap/atomic_file.hpp"
#include "graspmap/cloud_io.hpp"
#include "graspmap/file_hash.hpp"
#include "graspmap/grade_weights_io.hpp"
#include "graspmap/gripper_io.hpp"
#include "graspmap/input_file.hpp"
#include "graspmap/map_io.hpp"
#include "graspmap/so3_grid.hpp"
#include "map_cells.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

int mode_of(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 ? int(st.st_mode & 07777) : -1;
}

bool has_temp_files(const TempDir& dir) {
  for (const std::string& e : dir.entries())
    if (e.find(".tmp-") != std::string::npos) return true;
  return false;
}

/// A pid that no longer exists: a child that exits at once, reaped.
pid_t dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  return child;
}

// ------------------------------------------------------------------------------------------
// Output policy
// ------------------------------------------------------------------------------------------

TEST(OutputPolicy, NonRegularTargetsAreRefusedAndLeftAlone) {
  TempDir dir;
  const std::string fifo = dir.file("pipe.h5");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const std::string fifo_refused = fifo + ": cannot write: it is a FIFO";
  EXPECT_GRASPMAP_ERROR(write_file_atomically(fifo, "x"), fifo_refused.c_str(), "not a regular file");
  EXPECT_TRUE(fs::is_fifo(fifo));
  const std::string folder = dir.file("folder.json");
  fs::create_directory(folder);
  const std::string folder_refused = folder + ": cannot write: it is a folder";
  EXPECT_GRASPMAP_ERROR(check_output_path(folder), folder_refused.c_str());
  // A device node (the issue replaced the system's full device): a private copy where allowed.
  const std::string device = dir.file("full.h5");
  if (::mknod(device.c_str(), S_IFCHR | 0666, makedev(1, 7)) == 0) {
    EXPECT_GRASPMAP_ERROR(write_file_atomically(device, "x"), "it is a character device");
    EXPECT_TRUE(fs::is_character_file(device));
  }
  // Through a link: named with the link's path and its target.
  const std::string link = dir.file("link.h5");
  fs::create_symlink(fifo, link);
  const std::string link_refused = link + ": cannot write: '" + fifo + "' is a FIFO";
  EXPECT_GRASPMAP_ERROR(write_file_atomically(link, "x"), link_refused.c_str());
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_FALSE(has_temp_files(dir));
}

TEST(OutputPolicy, SymlinkIsWrittenThroughToItsTarget) {
  TempDir dir;
  fs::create_directory(dir.file("real"));
  const std::string target = dir.write("real/data.json", "old");
  const std::string link = dir.file("link.json");
  fs::create_symlink("real/data.json", link);  // relative to the link's folder
  write_file_atomically(link, "new");
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(fs::read_symlink(link), "real/data.json");
  EXPECT_EQ(test::slurp(target), "new");
  // A chain of links, the last one dangling: the file is created where it points.
  fs::create_symlink("link.json", dir.file("link2.json"));
  fs::create_symlink("real/fresh.json", dir.file("dangling.json"));
  write_file_atomically(dir.file("link2.json"), "chained");
  write_file_atomically(dir.file("dangling.json"), "fresh");
  EXPECT_EQ(test::slurp(target), "chained");
  EXPECT_EQ(test::slurp(dir.file("real/fresh.json")), "fresh");
  EXPECT_TRUE(fs::is_symlink(dir.file("dangling.json")));
  // A loop of links is refused with its path.
  fs::create_symlink("loop_b", dir.file("loop_a"));
  fs::create_symlink("loop_a", dir.file("loop_b"));
  EXPECT_GRASPMAP_ERROR(write_file_atomically(dir.file("loop_a"), "x"), "loop_a: cannot write",
                        "symbolic links");
}

TEST(OutputPolicy, PermissionBitsOfTheTargetAreKept) {
  TempDir dir;
  const std::string secret = dir.write("secret.json", "old");
  ASSERT_EQ(::chmod(secret.c_str(), 0600), 0);
  write_file_atomically(secret, "new");
  EXPECT_EQ(mode_of(secret), 0600);
  ASSERT_EQ(::chmod(secret.c_str(), 0640), 0);
  {
    AtomicFile out(secret);  // a writer that creates the temporary itself
    std::ofstream(out.temp_path()) << "external";
    out.commit();
  }
  EXPECT_EQ(mode_of(secret), 0640);
  EXPECT_EQ(test::slurp(secret), "external");
  // A new file: 0666 less the umask, as before.
  const mode_t mask = ::umask(022);
  write_file_atomically(dir.file("new.json"), "x");
  ::umask(mask);
  EXPECT_EQ(mode_of(dir.file("new.json")), 0644);
}

TEST(OutputPolicy, ProtectedInputsAreNeverReplaced) {
  TempDir dir;
  const std::string input = dir.write("object.obj", "v 0 0 0\n");
  protect_input(input);
  const std::string refused = input + ": cannot write: it is the input file '" + input + "'";
  EXPECT_GRASPMAP_ERROR(write_file_atomically(input, "map"), refused.c_str());
  // The same file through a link, a hard link and a relative path with '..'.
  fs::create_symlink(input, dir.file("alias.h5"));
  ASSERT_EQ(::link(input.c_str(), dir.file("hard.h5").c_str()), 0);
  fs::create_directory(dir.file("sub"));
  for (const std::string& other : {dir.file("alias.h5"), dir.file("hard.h5"), dir.file("sub/../object.obj")})
    EXPECT_GRASPMAP_ERROR(check_output_path(other), "it is the input file", "refusing to overwrite an input");
  EXPECT_EQ(test::slurp(input), "v 0 0 0\n");
  protect_input(dir.file("does-not-exist.obj"));  // ignored
  write_file_atomically(dir.file("does-not-exist.obj"), "fine");
  EXPECT_FALSE(has_temp_files(dir));
}

TEST(OutputPolicy, FolderIsCheckedBeforeWriting) {
  TempDir dir;
  const std::string missing = dir.file("missing_dir/map.h5");
  const std::string refused = missing + ": cannot write: folder";
  EXPECT_GRASPMAP_ERROR(check_output_path(missing), refused.c_str(), "does not exist");
  const std::string file = dir.write("plain", "x");
  EXPECT_GRASPMAP_ERROR(check_output_path(file + "/map.h5"), "is not a folder");
  if (::geteuid() != 0) {  // root writes anywhere
    fs::create_directory(dir.file("ro"));
    ASSERT_EQ(::chmod(dir.file("ro").c_str(), 0500), 0);
    EXPECT_GRASPMAP_ERROR(check_output_path(dir.file("ro/map.h5")), "is not writable");
    ::chmod(dir.file("ro").c_str(), 0700);
  }
  EXPECT_NO_THROW(check_output_path(dir.file("map.h5")));
  EXPECT_NO_THROW(check_output_path(file));  // an existing regular file may be replaced
}

// ------------------------------------------------------------------------------------------
// Temporaries: signals and stale ones
// ------------------------------------------------------------------------------------------

/// A child that installs the cleanup, starts a write of `path` (its temporary holds a partial
/// file) and waits; returns its pid and the temporary's path once the write is under way.
pid_t start_blocked_write(const std::string& path, std::string& temp) {
  int fds[2];
  if (::pipe(fds) != 0) return -1;
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(fds[0]);
    // The default actions first: a shell ignores SIGINT in the jobs it starts in the background
    // (and nohup SIGHUP), and the cleanup keeps an ignored signal ignored.
    for (const int sig : {SIGTERM, SIGINT, SIGHUP}) ::signal(sig, SIG_DFL);
    install_temporary_file_cleanup();
    AtomicFile out(path);
    std::ofstream(out.temp_path()) << std::string(1 << 20, 'p');  // a partial map
    const std::string& t = out.temp_path();
    if (::write(fds[1], t.data(), t.size()) != ssize_t(t.size())) ::_exit(5);
    ::close(fds[1]);
    for (;;) ::pause();
  }
  ::close(fds[1]);
  char buf[4096];
  ssize_t n = 0, got = 0;
  while ((n = ::read(fds[0], buf + got, sizeof buf - std::size_t(got))) > 0) got += n;
  ::close(fds[0]);
  temp.assign(buf, std::size_t(got));
  return child;
}

TEST(Temporaries, SignalDuringAWriteRemovesTheTemporary) {
  for (const int sig : {SIGTERM, SIGINT, SIGHUP}) {
    TempDir dir;
    const std::string path = dir.write("map.h5", "old map");
    std::string temp;
    const pid_t child = start_blocked_write(path, temp);
    ASSERT_GT(child, 0);
    ASSERT_FALSE(temp.empty()) << "the child did not start its write";
    EXPECT_TRUE(fs::exists(temp)) << temp;
    ASSERT_EQ(::kill(child, sig), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "status " << status << " signal " << sig;
    EXPECT_FALSE(fs::exists(temp)) << temp;
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"map.h5"});
    EXPECT_EQ(test::slurp(path), "old map");
  }
}

TEST(Temporaries, TemporaryOfAKilledWriterIsSweptByTheNextWrite) {
  TempDir dir;
  const std::string path = dir.write("map.h5", "old map");
  std::string temp;
  const pid_t child = start_blocked_write(path, temp);
  ASSERT_GT(child, 0);
  ASSERT_EQ(::kill(child, SIGKILL), 0);  // cannot be caught: the temporary stays
  ::waitpid(child, nullptr, 0);
  EXPECT_TRUE(fs::exists(temp));
  write_file_atomically(path, "new map");
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"map.h5"});
}

TEST(Temporaries, OnlyStaleTemporariesOfTheTargetAreSwept) {
  TempDir dir;
  const std::string dead = std::to_string(dead_pid()), live = std::to_string(::getppid());
  const std::string hex = "-0123456789abcdef";
  const std::vector<std::string> kept = {"map.h5.tmp-" + live + hex,           // a live process's write
                                         "map.h5.tmp-" + dead + "-0123",       // not our pattern
                                         "map.h5.tmp-" + dead + hex + ".bak",  // not our pattern
                                         "other.h5.tmp-" + dead + hex,         // another target's
                                         "map.h5"};
  for (const std::string& name : kept) dir.write(name, "x");
  dir.write("map.h5.tmp-" + dead + hex, "stale");
  fs::create_directory(dir.file("map.h5.tmp-" + dead + "-fedcba9876543210"));  // not a regular file
  write_file_atomically(dir.file("map.h5"), "new");
  std::vector<std::string> want = kept;
  want.push_back("map.h5.tmp-" + dead + "-fedcba9876543210");
  std::sort(want.begin(), want.end());
  EXPECT_EQ(dir.entries(), want);
}

// ------------------------------------------------------------------------------------------
// Inputs that are not regular files
// ------------------------------------------------------------------------------------------

/// Runs `read` in a child under a 20 s alarm (a FIFO or device could hang or fill memory) and
/// expects a graspmap::Error naming `path` and "not a regular file".
void expect_refused_at_once(const std::string& what, const std::string& path,
                            const std::function<void()>& read) {
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::alarm(20);
    try {
      read();
    } catch (const Error& e) {
      const std::string m = e.what();
      ::_exit(m.find(path) != std::string::npos && m.find("not a regular file") != std::string::npos ? 0 : 3);
    } catch (...) {
      ::_exit(4);
    }
    ::_exit(2);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << what << " " << path << ": status " << status << " (2: accepted, 3: message, 4: other exception, "
      << "signal 14: hung)";
}

TEST(Inputs, FifosDevicesAndFoldersAreRefusedAtOnce) {
  TempDir dir;
  for (const char* ext : {".pcd", ".ply", ".xyz", ".obj", ".stl", ".off", ".yaml", ".h5", ".json"}) {
    const std::string fifo = dir.file(std::string("pipe") + ext);
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
    const std::string zero = dir.file(std::string("zero") + ext),
                      random = dir.file(std::string("random") + ext);
    fs::create_symlink("/dev/zero", zero);
    fs::create_symlink("/dev/urandom", random);
    const std::string folder = dir.file(std::string("folder") + ext);
    fs::create_directory(folder);
    for (const std::string& path : {fifo, zero, random, folder}) {
      const std::string e = ext;
      if (e == ".pcd" || e == ".ply" || e == ".xyz") {
        expect_refused_at_once("read_cloud", path, [&] { read_cloud(path); });
        expect_refused_at_once("read_object_file", path, [&] { read_object_file(path, {}); });
      } else if (e == ".obj" || e == ".stl" || e == ".off") {
        expect_refused_at_once("read_mesh", path, [&] { read_mesh(path); });
      } else if (e == ".yaml") {
        expect_refused_at_once("load_gripper", path, [&] { load_gripper(path); });
        expect_refused_at_once("load_grade_weights", path, [&] { load_grade_weights(path); });
      } else if (e == ".h5") {
        expect_refused_at_once("read_map", path, [&] { read_map(path); });
      } else {
        expect_refused_at_once("read_input_file", path, [&] { read_input_file(path); });
        expect_refused_at_once("file_fnv1a64", path, [&] { file_fnv1a64(path); });
      }
    }
  }
  EXPECT_GRASPMAP_ERROR(read_input_file(dir.file("none.json")), "cannot open '", "No such file");
  const std::string ok = dir.write("ok.json", "{}");
  EXPECT_EQ(read_input_file(ok), "{}");
  EXPECT_EQ(read_input_file(ok, 1), "{");
}

TEST(Inputs, DeclaredCountsBeyondTheFileAreRefusedBeforeAllocating) {
  // Each declares ~2^40 elements in a file of a few hundred bytes: a reserve of the declared
  // count would throw std::bad_alloc / length_error (or trip ASan), not graspmap::Error.
  TempDir dir;
  const std::string huge = std::to_string(1LL << 40);
  const std::string pcd_head = "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " +
                               huge + "\nHEIGHT 1\nPOINTS " + huge + "\n";
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("a.pcd", pcd_head + "DATA ascii\n0 0 0\n")), "a.pcd",
                        "truncated");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("b.pcd", pcd_head + "DATA binary\n" + std::string(24, '\0'))),
                        "b.pcd", "truncated");
  const std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex " + huge +
                          "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("c.ply", ply + std::string(24, '\0'))), "c.ply", "truncated");
  EXPECT_GRASPMAP_ERROR(read_mesh(dir.write("d.off", "OFF\n" + huge + " " + huge + " 0\n0 0 0\n")), "d.off",
                        "truncated");
  std::string stl(80, ' ');
  test::append_bytes(stl, std::uint32_t(0xffffffffu));
  stl += std::string(100, '\0');
  EXPECT_GRASPMAP_ERROR(read_mesh(dir.write("e.stl", stl)), "e.stl", "4294967295 triangles");
}

// ------------------------------------------------------------------------------------------
// A map compressed with a filter this HDF5 library lacks
// ------------------------------------------------------------------------------------------

constexpr H5Z_filter_t kTestFilter = 305;  // the range 256-511 is reserved for testing

std::size_t identity_filter(unsigned, std::size_t, const unsigned[], std::size_t nbytes, std::size_t*,
                            void**) {
  return nbytes;
}

TEST(MapFilters, MissingFilterIsNamedWithItsDataset) {
  TempDir dir;
  GraspMap m;
  m.grid =
      make_grid(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(0.02)), 0.0, 0.01, 72);
  m.finger_count = 2;
  const std::vector<Eigen::Quaterniond> rots = hopf_grid(72);
  for (std::int64_t id : {3, 77}) m.cells.push_back(test::plausible_cell(m.grid, rots, id));
  const std::string path = dir.file("filtered.h5");
  write_map(m, path);

  // Rewrite /cells/position (a dataset without attributes) chunked through a filter registered for this write
  // only.
  const H5Z_class2_t filter{H5Z_CLASS_T_VERS,       kTestFilter, 1,       1,
                            "graspmap-test-filter", nullptr,     nullptr, identity_filter};
  ASSERT_GE(H5Zregister(&filter), 0);
  {
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    const hid_t old = H5Dopen2(file, "/cells/position", H5P_DEFAULT);
    const hid_t space = H5Dget_space(old);
    hsize_t dims[2] = {0, 0};
    H5Sget_simple_extent_dims(space, dims, nullptr);
    std::vector<double> values(dims[0] * dims[1]);
    ASSERT_GE(H5Dread(old, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
    H5Dclose(old);
    ASSERT_GE(H5Ldelete(file, "/cells/position", H5P_DEFAULT), 0);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 2, dims);
    ASSERT_GE(H5Pset_filter(dcpl, kTestFilter, H5Z_FLAG_MANDATORY, 0, nullptr), 0);
    const hid_t ds =
        H5Dcreate2(file, "/cells/position", H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    ASSERT_GE(ds, 0);
    ASSERT_GE(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
    H5Dclose(ds);
    H5Pclose(dcpl);
    H5Sclose(space);
    H5Fclose(file);
  }
  EXPECT_EQ(read_map(path).cells.size(), 2u);  // readable while the filter is there
  ASSERT_GE(H5Zunregister(kTestFilter), 0);
  EXPECT_EQ(
      test::error_message([&] { read_map(path); }),
      path +
          ": dataset '/cells/position' is compressed with HDF5 filter 305 'graspmap-test-filter', which "
          "this HDF5 library lacks (install its filter plugin, see HDF5_PLUGIN_PATH)");
}

}  // namespace
}  // namespace graspmap
