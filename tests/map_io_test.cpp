// HDF5 map files (map.hpp, docs/map-format.md), atomic writes (atomic_file.hpp), FNV-1a hashes.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#if __has_include(<hdf5.h>)
#include <hdf5.h>
#else
#include <hdf5/serial/hdf5.h>  // Debian keeps the serial headers here
#endif

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>

#include "graspmap/atomic_file.hpp"
#include "graspmap/error.hpp"
#include "graspmap/file_hash.hpp"
#include "graspmap/map.hpp"
#include "graspmap/map_io.hpp"
#include "graspmap/so3_grid.hpp"
#include "map_samples.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;

using test::edited_map;
using test::sample_map;
using test::TempDir;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

using test::same_bits;

void expect_identical(const GraspMap& a, const GraspMap& b) {
  EXPECT_EQ(a.grid.dims, b.grid.dims);
  EXPECT_TRUE(same_bits(a.grid.origin, b.grid.origin));
  EXPECT_TRUE(same_bits(a.grid.resolution, b.grid.resolution));
  EXPECT_EQ(a.grid.orientation_count, b.grid.orientation_count);
  EXPECT_EQ(a.method, b.method);
  EXPECT_EQ(a.version, b.version);
  EXPECT_EQ(a.gripper_name, b.gripper_name);
  EXPECT_EQ(a.gripper_yaml, b.gripper_yaml);
  EXPECT_EQ(a.input_file, b.input_file);
  EXPECT_EQ(a.input_hash, b.input_hash);
  EXPECT_TRUE(same_bits(a.input_from_object, b.input_from_object));
  EXPECT_EQ(a.object_points, b.object_points);
  EXPECT_TRUE(same_bits(a.object_radius, b.object_radius));
  EXPECT_TRUE(same_bits(a.weights.weights, b.weights.weights));
  EXPECT_EQ(a.timings, b.timings);
  EXPECT_EQ(a.parameters, b.parameters);
  EXPECT_EQ(a.finger_count, b.finger_count);
  EXPECT_EQ(a.counts.cells_in_grid, b.counts.cells_in_grid);
  EXPECT_EQ(a.counts.cells_evaluated, b.counts.cells_evaluated);
  EXPECT_EQ(a.counts.cells_collision_free, b.counts.cells_collision_free);
  EXPECT_EQ(a.counts.cells_graspable, b.counts.cells_graspable);
  ASSERT_EQ(a.cells.size(), b.cells.size());
  for (std::size_t i = 0; i < a.cells.size(); ++i) {
    const MapCell &x = a.cells[i], &y = b.cells[i];
    EXPECT_EQ(x.cell_id, y.cell_id);
    EXPECT_TRUE(same_bits(x.position, y.position)) << i;
    EXPECT_TRUE(std::memcmp(x.rotation.coeffs().data(), y.rotation.coeffs().data(), 32) == 0) << i;
    EXPECT_TRUE(same_bits(x.measures, y.measures)) << i;
    EXPECT_EQ(x.finger_support, y.finger_support) << i;
    ASSERT_EQ(x.finger_travel.size(), y.finger_travel.size());
    EXPECT_TRUE(x.finger_travel.empty() ||
                std::memcmp(x.finger_travel.data(), y.finger_travel.data(), 4 * x.finger_travel.size()) == 0);
  }
}

bool has_temp_files(const fs::path& folder) {
  for (const std::string& e : TempDir::entries_of(folder))
    if (e.find(".tmp-") != std::string::npos) return true;
  return false;
}

// ------------------------------------------------------------------------------------------
// Round trips
// ------------------------------------------------------------------------------------------

TEST(MapIo, RoundTripZeroCells) {
  TempDir dir;
  const GraspMap m = sample_map(0);
  ASSERT_TRUE(m.cells.empty());
  write_map(m, dir.file("empty.h5"));
  expect_identical(m, read_map(dir.file("empty.h5")));
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"empty.h5"});
}

TEST(MapIo, RoundTripSeveralCellsBitIdentical) {
  TempDir dir;
  GraspMap m = sample_map(40);
  ASSERT_GE(m.cells.size(), 30u);
  // Awkward values survive bit for bit.
  m.cells[0].measures[kEpsilonL1] = -0.0;
  m.cells[1].measures[kIsotropy] = std::numeric_limits<double>::denorm_min();
  m.cells[2].measures[kEpsilonLinf] = std::numeric_limits<double>::quiet_NaN();  // NaN: not computed
  m.cells[3].position.x() = 1.0 / 3.0;
  write_map(m, dir.file("map.h5"));
  expect_identical(m, read_map(dir.file("map.h5")));
}

TEST(MapIo, RoundTripWithoutFingersAndEmptyMetadata) {
  TempDir dir;
  GraspMap m = sample_map(5, 0);
  m.timings.clear();
  m.parameters.clear();
  m.gripper_yaml.clear();
  m.input_file.clear();
  write_map(m, dir.file("map.h5"));
  expect_identical(m, read_map(dir.file("map.h5")));
}

TEST(MapIo, ManyCellsAreChunkedAndCompressed) {
  TempDir dir;
  GraspMap m;
  m.grid =
      make_grid(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.2, 0.2, 0.2)), 0, 0.01, 72);
  m.finger_count = 2;
  for (std::int64_t id = 0; id < 20000; ++id) {
    MapCell c;
    c.cell_id = id * 7;
    c.position = m.grid.voxel_center(c.cell_id / 72);
    c.measures.fill(0.25);
    c.measures[kGrade] = double(id % 100) / 100;
    c.finger_support = {1, 2};
    c.finger_travel = {0.01f, 0.02f};
    m.cells.push_back(c);
  }
  const std::string path = dir.file("big.h5");
  write_map(m, path);
  expect_identical(m, read_map(path));

  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t ds = H5Dopen2(file, "/cells/measures", H5P_DEFAULT);
  ASSERT_GE(ds, 0);
  const hid_t plist = H5Dget_create_plist(ds);
  EXPECT_EQ(H5Pget_layout(plist), H5D_CHUNKED);
  bool deflate = false;
  for (int i = 0; i < H5Pget_nfilters(plist); ++i) {
    unsigned flags = 0, values[4] = {0};
    std::size_t nvalues = 4;
    char name[64];
    const H5Z_filter_t f =
        H5Pget_filter2(plist, unsigned(i), &flags, &nvalues, values, sizeof name, name, nullptr);
    if (f == H5Z_FILTER_DEFLATE) {
      deflate = true;
      EXPECT_EQ(values[0], 4u);
    }
  }
  EXPECT_TRUE(deflate);
  H5Pclose(plist);
  H5Dclose(ds);
  H5Fclose(file);
  // 20000 x 14 doubles of few distinct values: compression shrinks it well below the raw size.
  EXPECT_LT(fs::file_size(path), 20000u * 14 * 8 / 4);
}

TEST(MapIo, UnsortedCellsAreWrittenSorted) {
  TempDir dir;
  GraspMap m = sample_map(10);
  GraspMap shuffled = m;
  std::reverse(shuffled.cells.begin(), shuffled.cells.end());
  write_map(shuffled, dir.file("map.h5"));
  expect_identical(m, read_map(dir.file("map.h5")));
}

TEST(MapIo, InconsistentCellsAreRefusedBeforeWriting) {
  TempDir dir;
  GraspMap m = sample_map(5);
  m.cells[2].finger_support.pop_back();
  EXPECT_NE(test::error_message([&] { write_map(m, dir.file("bad.h5")); }).find("finger_count"),
            std::string::npos);
  m = sample_map(5);
  m.cells.push_back(m.cells.back());  // duplicate id
  EXPECT_NE(test::error_message([&] { write_map(m, dir.file("bad.h5")); }).find("appears twice"),
            std::string::npos);
  m = sample_map(5);
  m.cells.back().cell_id = m.grid.cell_count();
  EXPECT_NE(test::error_message([&] { write_map(m, dir.file("bad.h5")); }).find("outside the grid"),
            std::string::npos);
  EXPECT_TRUE(dir.entries().empty());
}

// ------------------------------------------------------------------------------------------
// Atomic writes
// ------------------------------------------------------------------------------------------

TEST(MapIoAtomic, MissingFolderThrowsWithPathAndLeavesNothing) {
  TempDir dir;
  const std::string path = dir.file("no/such/folder/map.h5");
  const std::string msg = test::error_message([&] { write_map(sample_map(3), path); });
  EXPECT_EQ(msg.rfind(path + ": cannot write", 0), 0u) << msg;
  EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;
  EXPECT_TRUE(dir.entries().empty());
}

TEST(MapIoAtomic, TargetThatIsAFolderIsLeftAlone) {
  TempDir dir;
  const std::string path = dir.file("map.h5");
  fs::create_directory(path);
  write_text(dir.file("map.h5/keep.txt"), "keep");
  const std::string msg = test::error_message([&] { write_map(sample_map(3), path); });
  EXPECT_EQ(msg.rfind(path + ":", 0), 0u) << msg;
  EXPECT_TRUE(fs::is_directory(path));
  EXPECT_EQ(read_text(dir.file("map.h5/keep.txt")), "keep");
  EXPECT_FALSE(has_temp_files(dir.path()));
}

TEST(MapIoAtomic, FailedOverwriteKeepsTheOldFile) {
  // A real mid-write I/O failure that root also hits: a file size limit (RLIMIT_FSIZE), set in
  // a child process so that the test process keeps its limits.
  TempDir dir;
  const std::string path = dir.file("map.h5");
  const GraspMap old_map = sample_map(4);
  write_map(old_map, path);
  const std::string old_bytes = read_text(path);
  ASSERT_GT(old_bytes.size(), 0u);

  GraspMap big = sample_map(0);
  big.grid =
      make_grid(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.3, 0.3, 0.3)), 0, 0.01, 72);
  big.finger_count = 0;
  for (std::int64_t id = 0; id < 50000; ++id) {
    MapCell c;
    c.cell_id = id;
    for (int k = 0; k < kMeasureCount; ++k) c.measures[std::size_t(k)] = std::sin(double(id * 31 + k));
    big.cells.push_back(c);
  }

  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{64 * 1024, 64 * 1024};
    if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(10);
    int code = 2;  // no exception
    try {
      write_map(big, path);
    } catch (const Error& e) {
      code = std::string(e.what()).rfind(path + ": cannot", 0) == 0 ? 0 : 3;
    } catch (...) {
      code = 4;
    }
    ::_exit(code);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "child status " << status;
  EXPECT_EQ(WEXITSTATUS(status), 0) << "2: no error, 3: message without the path, 10: setrlimit";
  EXPECT_EQ(read_text(path), old_bytes);
  expect_identical(old_map, read_map(path));
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"map.h5"});
}

TEST(MapIoAtomic, AtomicFileCommitAndDiscard) {
  TempDir dir;
  const std::string path = dir.file("out.txt");
  {
    AtomicFile f(path);
    EXPECT_EQ(f.final_path(), path);
    EXPECT_EQ(f.temp_path().rfind(path + ".tmp-" + std::to_string(::getpid()) + "-", 0), 0u);
    write_text(f.temp_path(), "draft");
    EXPECT_FALSE(fs::exists(path));
  }  // not committed: removed
  EXPECT_TRUE(dir.entries().empty());
  {
    AtomicFile f(path);
    write_text(f.temp_path(), "final");
    f.commit();
    EXPECT_TRUE(f.committed());
    EXPECT_THROW(f.commit(), Error);
  }
  EXPECT_EQ(read_text(path), "final");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.txt"});
  {
    AtomicFile f(path);  // never written: commit fails, old file intact
    EXPECT_NE(test::error_message([&] { f.commit(); }).find(path + ": cannot replace"), std::string::npos);
  }
  EXPECT_EQ(read_text(path), "final");
  // Two AtomicFiles for one path get different temporaries.
  AtomicFile a(path), b(path);
  EXPECT_NE(a.temp_path(), b.temp_path());
}

TEST(MapIoAtomic, WriteFileAtomically) {
  TempDir dir;
  const std::string path = dir.file("report.json");
  write_file_atomically(path, "{\"a\": 1}\n");
  EXPECT_EQ(read_text(path), "{\"a\": 1}\n");
  write_file_atomically(path, std::string_view("x\0y", 3));
  EXPECT_EQ(read_text(path), std::string("x\0y", 3));
  write_file_atomically(path, "");
  EXPECT_EQ(read_text(path), "");
  const std::string bad = dir.file("missing/report.json");
  EXPECT_EQ(test::error_message([&] { write_file_atomically(bad, "z"); }).rfind(bad + ": cannot write", 0),
            0u);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"report.json"});
}

// ------------------------------------------------------------------------------------------
// Reading bad files
// ------------------------------------------------------------------------------------------

TEST(MapIoRead, TextFileIsNotHdf5) {
  TempDir dir;
  const std::string path = dir.file("x.h5");
  write_text(path, "this is not a map\n");
  EXPECT_EQ(test::error_message([&] { read_map(path); }), path + ": not an HDF5 file (or truncated)");
  write_text(path, "");
  EXPECT_EQ(test::error_message([&] { read_map(path); }), path + ": not an HDF5 file (or truncated)");
}

TEST(MapIoRead, MissingFileAndFolder) {
  TempDir dir;
  EXPECT_EQ(test::error_message([&] {
              read_map(dir.file("none.h5"));
            }).rfind(dir.file("none.h5") + ": cannot open", 0),
            0u);
  EXPECT_EQ(test::error_message([&] {
              read_map(dir.path().string());
            }).rfind(dir.path().string() + ": cannot open", 0),
            0u);
}

TEST(MapIoRead, TruncatedCopiesAreRefused) {
  TempDir dir;
  const std::string path = dir.file("map.h5");
  write_map(sample_map(30), path);
  const std::string bytes = read_text(path);
  for (std::size_t keep :
       {std::size_t(0), std::size_t(7), std::size_t(100), bytes.size() / 2, bytes.size() - 1}) {
    const std::string cut = dir.file("cut.h5");
    write_text(cut, bytes.substr(0, keep));
    EXPECT_EQ(test::error_message([&] { read_map(cut); }), cut + ": not an HDF5 file (or truncated)") << keep;
  }
}

TEST(MapIoRead, MissingDatasetIsNamed) {
  TempDir dir;
  const std::string path =
      edited_map(dir, [](hid_t f) { EXPECT_GE(H5Ldelete(f, "/cells/measures", H5P_DEFAULT), 0); });
  EXPECT_EQ(test::error_message([&] { read_map(path); }), path + ": missing dataset '/cells/measures'");
}

TEST(MapIoRead, MissingGroupAndAttributesAreNamed) {
  TempDir dir;
  std::string path = edited_map(dir, [](hid_t f) { EXPECT_GE(H5Ldelete(f, "/metadata", H5P_DEFAULT), 0); });
  EXPECT_EQ(test::error_message([&] { read_map(path); }), path + ": missing group '/metadata'");
  path = edited_map(dir, [](hid_t f) { EXPECT_GE(H5Adelete(f, "method"), 0); });
  EXPECT_EQ(test::error_message([&] { read_map(path); }), path + ": missing attribute 'method' on '/'");
  path = edited_map(dir, [](hid_t f) {
    const hid_t g = H5Gopen2(f, "/grid", H5P_DEFAULT);
    EXPECT_GE(H5Adelete(g, "resolution"), 0);
    H5Gclose(g);
  });
  EXPECT_EQ(test::error_message([&] { read_map(path); }),
            path + ": missing attribute 'resolution' on '/grid'");
  path = edited_map(dir, [](hid_t f) {
    const hid_t d = H5Dopen2(f, "/cells/measures", H5P_DEFAULT);
    EXPECT_GE(H5Adelete(d, "names"), 0);
    H5Dclose(d);
  });
  EXPECT_EQ(test::error_message([&] { read_map(path); }),
            path + ": missing attribute 'names' on '/cells/measures'");
}

TEST(MapIoRead, WrongShapesAndFormatAreRefused) {
  TempDir dir;
  // /cells/position replaced by an n x 2 dataset.
  std::string path = edited_map(dir, [](hid_t f) {
    EXPECT_GE(H5Ldelete(f, "/cells/position", H5P_DEFAULT), 0);
    const hsize_t dims[2] = {6, 2};
    const hid_t space = H5Screate_simple(2, dims, nullptr);
    const hid_t ds =
        H5Dcreate2(f, "/cells/position", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dclose(ds);
    H5Sclose(space);
  });
  EXPECT_EQ(test::error_message([&] { read_map(path); }),
            path + ": dataset '/cells/position' has 2 columns, expected 3");
  // A plain HDF5 file that is not a map.
  path = dir.file("other.h5");
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  H5Fclose(f);
  EXPECT_EQ(test::error_message([&] { read_map(path); }), path + ": missing attribute 'format' on '/'");
}

TEST(MapIoRead, NullVariableLengthStringsReadAsEmpty) {
  TempDir dir;
  const auto null_string = [](hid_t f) {
    const hid_t type = H5Tcopy(H5T_C_S1);
    EXPECT_GE(H5Tset_size(type, H5T_VARIABLE), 0);
    const hid_t space = H5Screate(H5S_SCALAR);
    const char* none = nullptr;
    EXPECT_GE(H5Adelete(f, "version"), 0);
    const hid_t a = H5Acreate2(f, "version", type, space, H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(H5Awrite(a, type, &none), 0);
    H5Aclose(a);
    EXPECT_GE(H5Ldelete(f, "/metadata/gripper_yaml", H5P_DEFAULT), 0);
    const hid_t ds =
        H5Dcreate2(f, "/metadata/gripper_yaml", type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &none), 0);
    H5Dclose(ds);
    H5Sclose(space);
    H5Tclose(type);
  };
  const GraspMap m = read_map(edited_map(dir, null_string));
  EXPECT_EQ(m.version, "");
  EXPECT_EQ(m.gripper_yaml, "");
  EXPECT_EQ(m.gripper_name, sample_map(6).gripper_name);
}

TEST(MapIoRead, DamagedChunkIsAMalformedMapAndHdf5StaysQuiet) {
  TempDir dir;
  const std::string path = dir.file("map.h5");
  write_map(sample_map(30), path);
  // Where the first (deflated) chunk of /cells/measures lies in the file.
  haddr_t addr = HADDR_UNDEF;
  hsize_t size = 0;
  {
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    const hid_t ds = H5Dopen2(file, "/cells/measures", H5P_DEFAULT);
    const hid_t space = H5Dget_space(ds);
    EXPECT_GE(H5Dget_chunk_info(ds, space, 0, nullptr, nullptr, &addr, &size), 0);
    H5Sclose(space);
    H5Dclose(ds);
    H5Fclose(file);
  }
  std::string bytes = read_text(path);
  ASSERT_NE(addr, HADDR_UNDEF);
  ASSERT_GT(size, 0u);
  ASSERT_LE(addr + size, bytes.size());
  for (hsize_t i = addr; i < addr + size; ++i) bytes[i] = char(~bytes[i]);  // no longer a zlib stream
  write_text(path, bytes);
  testing::internal::CaptureStderr();
  const std::string msg = test::error_message([&] { read_map(path); });
  const std::string printed = testing::internal::GetCapturedStderr();
  EXPECT_EQ(msg, path + ": malformed map: H5Dread failed (the file may be truncated)");
  EXPECT_EQ(printed, "") << "HDF5 printed its error stack";
}

// ------------------------------------------------------------------------------------------
// Hashes
// ------------------------------------------------------------------------------------------

TEST(MapIoHash, Fnv1a64KnownValues) {
  TempDir dir;
  write_text(dir.file("empty"), "");
  write_text(dir.file("a"), "a");
  write_text(dir.file("foobar"), "foobar");
  EXPECT_EQ(file_fnv1a64(dir.file("empty")), "cbf29ce484222325");
  EXPECT_EQ(file_fnv1a64(dir.file("a")), "af63dc4c8601ec8c");
  EXPECT_EQ(file_fnv1a64(dir.file("foobar")), "85944171f73967e8");
  // Larger than the read buffer: same as hashing the bytes in one go.
  std::string big(200000, '\0');
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = char(i * 131 % 251);
  write_text(dir.file("big"), big);
  EXPECT_EQ(file_fnv1a64(dir.file("big")), hex16(fnv1a64(big)));
  EXPECT_EQ(test::error_message([&] {
              file_fnv1a64(dir.file("none"));
            }).rfind(dir.file("none") + ": cannot read", 0),
            0u);
}

}  // namespace
}  // namespace graspmap
