// Reading clouds (PCD, PLY, XYZ) and meshes (OBJ, STL, OFF, PLY), mesh sampling, and the
// error messages of malformed files. Real files from ../shared/data when present.
#include <gtest/gtest.h>

#include <cstring>

#include <cmath>
#include <limits>
#include <random>
#include <set>

#include "geometry/point_index.hpp"
#include "graspmap/cloud.hpp"
#include "graspmap/cloud_io.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

using test::append_bytes;
using test::TempDir;
using V3 = Eigen::Vector3d;
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

void expect_near(const V3& a, const V3& b, double tol = 1e-6) {
  EXPECT_LT((a - b).norm(), tol) << "got " << a.transpose() << ", expected " << b.transpose();
}

// A small greedy LZF compressor (brute-force match search) for the binary_compressed tests.
std::string lzf_compress(const std::string& in) {
  std::string out, lit;
  const auto flush = [&] {
    while (!lit.empty()) {
      const std::size_t n = std::min<std::size_t>(32, lit.size());
      out += char(n - 1);
      out.append(lit, 0, n);
      lit.erase(0, n);
    }
  };
  std::size_t i = 0;
  while (i < in.size()) {
    std::size_t best_len = 0, best_off = 0;
    for (std::size_t off = 1; off <= std::min<std::size_t>(i, 8192); ++off) {
      std::size_t len = 0;
      while (i + len < in.size() && len < 264 && in[i + len] == in[i - off + len]) ++len;
      if (len > best_len) best_len = len, best_off = off;
    }
    if (best_len >= 3) {
      flush();
      const std::size_t len = best_len - 2, o = best_off - 1;
      if (len < 7) {
        out += char((len << 5) | (o >> 8));
      } else {
        out += char((7 << 5) | (o >> 8));
        out += char(len - 7);
      }
      out += char(o & 0xff);
      i += best_len;
    } else {
      lit += in[i++];
    }
  }
  flush();
  return out;
}

// ---------------------------------------------------------------------------------- PCD

TEST(CloudPcd, AsciiSkipsOtherFieldsAndNormalisesNormals) {
  TempDir dir;
  const std::string path = dir.write("a.pcd",
                                     "# .PCD v0.7\nVERSION 0.7\n"
                                     "FIELDS x rgb y z normal_x normal_y normal_z hist curvature\n"
                                     "SIZE 4 4 4 4 4 4 4 4 4\nTYPE F U F F F F F F F\n"
                                     "COUNT 1 1 1 1 1 1 1 3 1\nWIDTH 2\nHEIGHT 1\n"
                                     "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n"
                                     "1.5 4278190080 -2 3e-1 0 0 2 7 8 9 0.1\n"
                                     "\n"
                                     "4 0 5 6 0 3 4 1 1 1 0\n");
  const Cloud c = read_cloud(path);
  ASSERT_EQ(c.points.size(), 2u);
  expect_near(c.points[0], V3(1.5, -2, 0.3));
  expect_near(c.points[1], V3(4, 5, 6));
  ASSERT_EQ(c.normals.size(), 2u);
  expect_near(c.normals[0], V3(0, 0, 1));
  expect_near(c.normals[1], V3(0, 0.6, 0.8));
  ASSERT_TRUE(c.viewpoint.has_value());  // a VIEWPOINT line, even the identity, counts as set
  expect_near(*c.viewpoint, V3::Zero());
  EXPECT_FALSE(c.from_mesh);
  EXPECT_EQ(c.source, path);
}

TEST(CloudPcd, NoViewpointLineLeavesItUnset) {
  TempDir dir;
  const Cloud c = read_cloud(dir.write(
      "b.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n"));
  ASSERT_EQ(c.points.size(), 1u);
  EXPECT_FALSE(c.viewpoint.has_value());
  EXPECT_TRUE(c.normals.empty());
}

TEST(CloudPcd, ViewpointTranslationIsRead) {
  TempDir dir;
  const Cloud c = read_cloud(dir.write("v.pcd",
                                       "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                                       "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0.5 -1 2 0 1 0 0\n"
                                       "POINTS 1\nDATA ascii\n1 2 3\n"));
  ASSERT_TRUE(c.viewpoint.has_value());
  expect_near(*c.viewpoint, V3(0.5, -1, 2));
}

// Organised 3x2 binary cloud: x y z (float), rgb (uint32), intensity (double); two NaN points.
std::string organised_binary_pcd(bool doubles_xyz) {
  std::string s = "VERSION 0.7\nFIELDS x y z rgb intensity\n";
  s += doubles_xyz ? "SIZE 8 8 8 4 8\nTYPE F F F U F\n" : "SIZE 4 4 4 4 8\nTYPE F F F U F\n";
  s += "COUNT 1 1 1 1 1\nWIDTH 3\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 6\nDATA binary\n";
  for (int i = 0; i < 6; ++i) {
    const bool nan = i == 1 || i == 4;
    for (int a = 0; a < 3; ++a) {
      const float v = nan ? kNaNf : float(i * 10 + a);
      if (doubles_xyz)
        append_bytes(s, double(v));
      else
        append_bytes(s, v);
    }
    append_bytes(s, std::uint32_t(0xff00ff00u));
    append_bytes(s, 123.0);
  }
  return s;
}

TEST(CloudPcd, BinaryOrganisedDropsNaNPoints) {
  TempDir dir;
  for (bool doubles : {false, true}) {
    const Cloud c = read_cloud(dir.write("o.pcd", organised_binary_pcd(doubles)));
    ASSERT_EQ(c.points.size(), 4u) << "doubles=" << doubles;
    expect_near(c.points[0], V3(0, 1, 2));
    expect_near(c.points[1], V3(20, 21, 22));
    expect_near(c.points[2], V3(30, 31, 32));
    expect_near(c.points[3], V3(50, 51, 52));
  }
}

// binary_compressed: fields x y z normal_x normal_y normal_z rgba, column-wise, LZF.
std::string compressed_pcd(int n, std::string* raw_out = nullptr) {
  std::string raw;
  for (int f = 0; f < 7; ++f)
    for (int i = 0; i < n; ++i) {
      if (f == 6) {
        append_bytes(raw, std::uint32_t(0x11223344));
        continue;
      }
      float v = 0;
      if (f < 3)
        v = (i == 3) ? kNaNf : float(i % 4) * 0.25f + float(f);  // repetitive
      else
        v = (f == 5) ? 1.0f : 0.0f;
      append_bytes(raw, v);
    }
  const std::string packed = lzf_compress(raw);
  std::string s =
      "VERSION 0.7\nFIELDS x y z normal_x normal_y normal_z rgba\nSIZE 4 4 4 4 4 4 4\n"
      "TYPE F F F F F F U\nCOUNT 1 1 1 1 1 1 1\nWIDTH " +
      std::to_string(n) + "\nHEIGHT 1\nPOINTS " + std::to_string(n) + "\nDATA binary_compressed\n";
  append_bytes(s, std::uint32_t(packed.size()));
  append_bytes(s, std::uint32_t(raw.size()));
  if (raw_out) *raw_out = raw;
  return s + packed;
}

TEST(CloudPcd, BinaryCompressedColumnWise) {
  TempDir dir;
  std::string raw;
  const std::string file = compressed_pcd(40, &raw);
  ASSERT_LT(file.size(), raw.size()) << "the test compressor should use back references";
  const Cloud c = read_cloud(dir.write("c.pcd", file));
  ASSERT_EQ(c.points.size(), 39u);  // point 3 is NaN
  ASSERT_EQ(c.normals.size(), 39u);
  for (std::size_t k = 0; k < c.points.size(); ++k) {
    const int i = int(k < 3 ? k : k + 1);
    const double v = (i % 4) * 0.25;
    expect_near(c.points[k], V3(v, v + 1, v + 2));
    expect_near(c.normals[k], V3(0, 0, 1));
  }
}

TEST(CloudPcd, MalformedFilesNameFileAndProblem) {
  TempDir dir;
  const std::string head = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("obj.pcd", head + "WIDTH 1\nPOINTS abc\nDATA ascii\n1 2 3\n")),
                        "obj.pcd: ", "header field 'POINTS'", "non-negative integer", "'abc'");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("huge.pcd", head +
                                                             "WIDTH 1000000000000\nHEIGHT 1\n"
                                                             "POINTS 1000000000000\nDATA binary\n" +
                                                             std::string(24, '\0'))),
                        "huge.pcd: ", "truncated", "1000000000000 points", "ends after 2");
  EXPECT_GRASPMAP_ERROR(
      read_cloud(dir.write("short.pcd", head + "WIDTH 3\nPOINTS 3\nDATA ascii\n1 2 3\n4 5 6\n")),
      "short.pcd: ", "truncated", "expected 3 points", "ends after 2");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("vals.pcd", head + "WIDTH 1\nPOINTS 1\nDATA ascii\n1 2\n")),
                        "vals.pcd: ", "point 1", "expected 3 values, got 2");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("num.pcd", head + "WIDTH 1\nPOINTS 1\nDATA ascii\n1 zz 3\n")),
                        "num.pcd: ", "field 'y'", "'zz'");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("nodata.pcd", head + "WIDTH 1\nPOINTS 1\n")),
                        "nodata.pcd: ", "no DATA");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("noz.pcd",
                                             "FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\n"
                                             "POINTS 1\nDATA ascii\n1 2\n")),
                        "noz.pcd: ", "no 'z' field");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("wh.pcd", head + "WIDTH 4\nHEIGHT 2\nPOINTS 7\nDATA ascii\n")),
                        "wh.pcd: ", "WIDTH x HEIGHT", "POINTS 7");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("type.pcd",
                                             "FIELDS x y z\nSIZE 4 4 4\nTYPE F Q F\n"
                                             "WIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n")),
                        "type.pcd: ", "'TYPE'", "'Q'");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("size.pcd", "FIELDS x y z\nSIZE 4 4\nTYPE F F F\n")),
                        "size.pcd: ", "'SIZE'", "expected 3 values");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("fmt.pcd", head + "WIDTH 1\nPOINTS 1\nDATA zip\n")),
                        "fmt.pcd: ", "'DATA'", "'zip'");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("junk.pcd", "hello world\n")),
                        "junk.pcd: ", "unknown keyword 'hello'");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("empty.pcd", head + "WIDTH 0\nPOINTS 0\nDATA ascii\n")),
                        "empty.pcd: ", "no finite points");
  EXPECT_GRASPMAP_ERROR(
      read_cloud(dir.write("nan.pcd", head + "WIDTH 1\nPOINTS 1\nDATA ascii\nnan nan nan\n")),
      "nan.pcd: ", "no finite points");
}

TEST(CloudPcd, MalformedCompressedData) {
  TempDir dir;
  const std::string good = compressed_pcd(40);
  const std::size_t sizes = good.find("binary_compressed\n") + 18;
  std::string bad_raw = good;  // uncompressed size that does not match POINTS x point size
  bad_raw[sizes + 4] = char(bad_raw[sizes + 4] + 1);
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("r.pcd", bad_raw)), "r.pcd: ", "uncompressed size");
  std::string bad_packed = good;  // compressed size beyond the end of the file
  bad_packed[sizes + 2] = char(0x7f);
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("p.pcd", bad_packed)), "p.pcd: ", "truncated");
  std::string corrupt = good;  // a back reference before the start of the output
  corrupt[sizes + 8] = char(0xe0);
  corrupt[sizes + 9] = char(0x00);
  corrupt[sizes + 10] = char(0xff);
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("z.pcd", corrupt)), "z.pcd: ", "corrupt LZF");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("t.pcd", good.substr(0, sizes + 4))), "t.pcd: ", "truncated");
  // A huge claimed size in a tiny file must fail before allocating anything.
  std::string huge = good.substr(0, sizes);
  huge.replace(huge.find("WIDTH 40"), 8, "WIDTH 100000000");
  huge.replace(huge.find("POINTS 40"), 9, "POINTS 100000000");
  append_bytes(huge, std::uint32_t(10));
  append_bytes(huge, std::uint32_t(2800000000u));
  huge += std::string(10, '\0');
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("h.pcd", huge)), "h.pcd: ");
}

// ---------------------------------------------------------------------------------- PLY

TEST(CloudPly, AsciiWithNormalsColoursAndExtraElements) {
  TempDir dir;
  const Cloud c = read_cloud(dir.write("a.ply",
                                       "ply\nformat ascii 1.0\ncomment hi\n"
                                       "element camera 1\nproperty float fov\nproperty list uchar int ids\n"
                                       "element vertex 3\nproperty float32 x\nproperty double y\n"
                                       "property float z\nproperty uchar red\nproperty float nx\n"
                                       "property float ny\nproperty float nz\nproperty float s\n"
                                       "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                       "60 2 7 8\n"
                                       "1 2 3 255 0 0 3 0.5\n4 5 6 0 1 0 0 0.5\n7 8 9 1 0 1 0 0\n"
                                       "3 0 1 2\n"));
  ASSERT_EQ(c.points.size(), 3u);
  expect_near(c.points[0], V3(1, 2, 3));
  expect_near(c.points[2], V3(7, 8, 9));
  ASSERT_EQ(c.normals.size(), 3u);
  expect_near(c.normals[0], V3(0, 0, 1));
  expect_near(c.normals[1], V3(1, 0, 0));
  EXPECT_FALSE(c.viewpoint.has_value());
}

std::string binary_ply(bool big) {
  std::string s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\nelement extra 2\nproperty list uchar int stuff\nproperty short q\n"
                  "element vertex 4\nproperty float x\nproperty float y\nproperty double z\n"
                  "property uchar red\nproperty float nx\nproperty float ny\nproperty float nz\n"
                  "element face 2\nproperty uchar flags\nproperty list uint8 uint32 vertex_index\n"
                  "element edge 1\nproperty int a\nend_header\n";
  append_bytes(s, std::uint8_t(2), big);
  append_bytes(s, std::int32_t(1), big);
  append_bytes(s, std::int32_t(2), big);
  append_bytes(s, std::int16_t(-3), big);
  append_bytes(s, std::uint8_t(0), big);
  append_bytes(s, std::int16_t(4), big);
  const float xy[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int i = 0; i < 4; ++i) {
    append_bytes(s, xy[i][0], big);
    append_bytes(s, xy[i][1], big);
    append_bytes(s, double(i) * 0.5, big);
    append_bytes(s, std::uint8_t(200), big);
    append_bytes(s, 0.0f, big);
    append_bytes(s, 0.0f, big);
    append_bytes(s, -2.0f, big);
  }
  append_bytes(s, std::uint8_t(9), big);  // a quad: fan-triangulated
  append_bytes(s, std::uint8_t(4), big);
  for (std::uint32_t i : {0u, 1u, 2u, 3u}) append_bytes(s, i, big);
  append_bytes(s, std::uint8_t(9), big);
  append_bytes(s, std::uint8_t(3), big);
  for (std::uint32_t i : {0u, 2u, 1u}) append_bytes(s, i, big);
  append_bytes(s, std::int32_t(5), big);
  return s;
}

TEST(CloudPly, BinaryLittleAndBigEndianCloudAndMesh) {
  TempDir dir;
  for (bool big : {false, true}) {
    const std::string path = dir.write(big ? "be.ply" : "le.ply", binary_ply(big));
    const Cloud c = read_cloud(path);
    ASSERT_EQ(c.points.size(), 4u) << "big=" << big;
    expect_near(c.points[2], V3(1, 1, 1.0));
    expect_near(c.points[3], V3(0, 1, 1.5));
    ASSERT_EQ(c.normals.size(), 4u);
    expect_near(c.normals[1], V3(0, 0, -1));
    EXPECT_TRUE(is_mesh_file(path));
    const Mesh m = read_mesh(path);
    ASSERT_EQ(m.vertices.size(), 4u);
    ASSERT_EQ(m.faces.size(), 3u);
    EXPECT_EQ(m.faces[0], Eigen::Vector3i(0, 1, 2));
    EXPECT_EQ(m.faces[1], Eigen::Vector3i(0, 2, 3));
    EXPECT_EQ(m.faces[2], Eigen::Vector3i(0, 2, 1));
  }
}

TEST(CloudPly, MalformedFilesNameFileAndProblem) {
  TempDir dir;
  const std::string head =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1200\n"
      "property float x\nproperty float y\nproperty float z\nend_header\n";
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("x.ply", head + std::string(37 * 12 + 5, '\0'))),
                        "x.ply: truncated: expected 1200 vertices, file ends after 37");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("big.ply",
                                             "ply\nformat ascii 1.0\nelement vertex 1000000000000\n"
                                             "property float x\nproperty float y\n"
                                             "property float z\nend_header\n1 2 3\n")),
                        "big.ply: truncated", "ends after 1");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("t.ply",
                                             "ply\nformat ascii 1.0\nelement vertex 1\n"
                                             "property flt x\nend_header\n")),
                        "t.ply: ", "header line 4", "unknown property type 'flt'");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("e.ply",
                                             "ply\nformat ascii 1.0\nelement vertex 1\n"
                                             "property float x\n")),
                        "e.ply: ", "end_header");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("n.ply", "plyx\n")), "n.ply: ", "not a PLY file");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("f.ply", "ply\nformat binary_middle_endian 1.0\n")),
                        "f.ply: ", "format");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("nz.ply",
                                             "ply\nformat ascii 1.0\nelement vertex 1\n"
                                             "property float x\nproperty float y\nend_header\n1 2\n")),
                        "nz.ply: ", "no scalar property 'z'");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("v.ply",
                                             "ply\nformat ascii 1.0\nelement vertex 1\n"
                                             "property float x\nproperty float y\nproperty float z\n"
                                             "end_header\n1 2 abc\n")),
                        "v.ply: ", "vertex 0", "'abc'");
  EXPECT_GRASPMAP_ERROR(read_mesh(dir.write("i.ply",
                                            "ply\nformat ascii 1.0\nelement vertex 3\n"
                                            "property float x\nproperty float y\nproperty float z\n"
                                            "element face 1\nproperty list uchar int vertex_indices\n"
                                            "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n")),
                        "i.ply: ", "face 0", "index 3 out of range");
  const std::string no_faces = dir.write("nf.ply",
                                         "ply\nformat ascii 1.0\nelement vertex 3\n"
                                         "property float x\nproperty float y\nproperty float z\n"
                                         "end_header\n0 0 0\n1 0 0\n0 1 0\n");
  EXPECT_FALSE(is_mesh_file(no_faces));
  EXPECT_GRASPMAP_ERROR(read_mesh(no_faces), "nf.ply: ", "no faces");
}

// ---------------------------------------------------------------------------------- XYZ

TEST(CloudText, XyzCommentsBlankLinesCommasAndNormals) {
  TempDir dir;
  const Cloud a = read_cloud(dir.write("a.xyz", "# comment\n\n1 2 3\n 4\t5 6  # trailing\n7,8,9\n"));
  ASSERT_EQ(a.points.size(), 3u);
  expect_near(a.points[1], V3(4, 5, 6));
  expect_near(a.points[2], V3(7, 8, 9));
  EXPECT_TRUE(a.normals.empty());
  const Cloud b =
      read_cloud(dir.write("b.txt", "x,y,z,nx,ny,nz\n1, 2, 3, 0, 2, 0\nnan 0 0 1 0 0\n4 5 6 0 0 -1\n"));
  ASSERT_EQ(b.points.size(), 2u);  // the NaN point is dropped with its normal
  ASSERT_EQ(b.normals.size(), 2u);
  expect_near(b.normals[0], V3(0, 1, 0));
  expect_near(b.normals[1], V3(0, 0, -1));
  const Cloud c = read_cloud(dir.write("c.pts", "2\n1 1 1\n2 2 2\n"));
  EXPECT_EQ(c.points.size(), 2u);
}

TEST(CloudText, MalformedFiles) {
  TempDir dir;
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("empty.xyz", "# nothing\n\n")), "empty.xyz: no finite points");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("bad.xyz", "1 2 3\n4 five 6\n")), "bad.xyz: ", "line 2",
                        "'five'");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("cols.xyz", "1 2 3\n4 5 6 7 8 9\n")), "cols.xyz: ", "line 2",
                        "expected 3 values, got 6");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("four.txt", "1 2 3 4\n")), "four.txt: ", "line 1",
                        "3 or 6 values");
}

TEST(CloudRead, UnknownFormatAndMissingFile) {
  TempDir dir;
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.write("foo.abc", "1 2 3\n")),
                        "foo.abc: unknown file format '.abc' (expected .pcd, .ply, .xyz, .txt, .pts, "
                        ".obj, .stl, .off)");
  EXPECT_GRASPMAP_ERROR(read_cloud("nofile.pcd"), "cannot open 'nofile.pcd': No such file or directory");
  EXPECT_GRASPMAP_ERROR(read_mesh("nofile.obj"), "cannot open 'nofile.obj': No such file or directory");
  EXPECT_GRASPMAP_ERROR(read_object_file("nofile.xyz", {}), "cannot open 'nofile.xyz'");
  EXPECT_GRASPMAP_ERROR(read_mesh(dir.write("c.xyz", "1 2 3\n")), "c.xyz: ", "not a mesh");
  EXPECT_GRASPMAP_ERROR(read_cloud(dir.path().string() + "/"), "no file extension");
  EXPECT_FALSE(is_mesh_file("cloud.pcd"));
  EXPECT_TRUE(is_mesh_file("thing.OBJ"));
  EXPECT_TRUE(is_mesh_file("thing.stl"));
  EXPECT_TRUE(is_mesh_file("thing.off"));
}

// ---------------------------------------------------------------------------------- meshes

// Unit cube [0,1]^3 as OBJ with quads, mixed reference styles and negative indices.
const char* kCubeObj =
    "# cube\nmtllib x.mtl\no cube\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\n"
    "v 0 1 1\nvt 0 0\nvn 0 0 1\ns off\n"
    "f 1 4 3 2\n"                  // bottom (-z)
    "f 5/1 6/1 7/1 8/1\n"          // top (+z)
    "f 1//1 2//1 6//1 5//1\n"      // -y
    "f 2/1/1 3/1/1 7/1/1 6/1/1\n"  // +x
    "f -5 -1 -2 -6\n"              // 4 8 7 3: +y (relative to the 8 vertices)
    "f 1 5 8\nf 1 8 4\n";          // -x as two triangles

TEST(CloudMesh, ObjReferencesAndFanTriangulation) {
  TempDir dir;
  const Mesh m = read_mesh(dir.write("cube.obj", kCubeObj));
  ASSERT_EQ(m.vertices.size(), 8u);
  ASSERT_EQ(m.faces.size(), 12u);
  EXPECT_EQ(m.faces[0], Eigen::Vector3i(0, 3, 2));
  EXPECT_EQ(m.faces[1], Eigen::Vector3i(0, 2, 1));
  EXPECT_EQ(m.faces[8], Eigen::Vector3i(3, 7, 6));  // negative indices: -5 -> vertex 4 (1-based)
  expect_near(m.vertices[6], V3(1, 1, 1));
}

void expect_outward_cube_samples(const Cloud& c, std::size_t count) {
  ASSERT_EQ(c.points.size(), count);
  ASSERT_EQ(c.normals.size(), count);
  EXPECT_TRUE(c.from_mesh);
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const V3& p = c.points[i];
    ASSERT_TRUE((p.array() >= -1e-9).all() && (p.array() <= 1 + 1e-9).all()) << p.transpose();
    // The normal is the axis of the face the point lies on, pointing away from the centre.
    int axis = 0;
    c.normals[i].cwiseAbs().maxCoeff(&axis);
    EXPECT_NEAR(std::fabs(c.normals[i][axis]), 1.0, 1e-9);
    const double side = c.normals[i][axis] > 0 ? 1.0 : 0.0;
    EXPECT_NEAR(p[axis], side, 1e-9) << "point " << p.transpose() << " normal " << c.normals[i].transpose();
  }
}

std::vector<double> sorted_neighbour_distances(const std::vector<V3>& pts) {
  const PointIndex index(pts);
  std::vector<double> nn;
  std::vector<int> ids;
  std::vector<double> d2;
  for (const auto& p : pts) {
    index.knn(p, 2, ids, d2);
    nn.push_back(std::sqrt(d2[1]));
  }
  std::sort(nn.begin(), nn.end());
  return nn;
}

TEST(CloudMesh, SampleMeshEvenDeterministicOutward) {
  TempDir dir;
  const Mesh m = read_mesh(dir.write("cube.obj", kCubeObj));
  SamplingParams sp;
  sp.point_count = 600;
  const Cloud a = sample_mesh(m, sp, "cube.obj");
  expect_outward_cube_samples(a, 600);
  EXPECT_EQ(a.source, "cube.obj");
  const Cloud b = sample_mesh(m, sp, "cube.obj");
  for (std::size_t i = 0; i < a.points.size(); ++i) ASSERT_EQ(a.points[i], b.points[i]);
  sp.seed = 2;
  const Cloud c = sample_mesh(m, sp, "cube.obj");
  EXPECT_NE(a.points[0], c.points[0]);

  // Inside-out winding: normals must still point outward.
  Mesh inverted = m;
  for (auto& f : inverted.faces) std::swap(f[1], f[2]);
  expect_outward_cube_samples(sample_mesh(inverted, sp, "inv"), 600);

  // Evenness: Poisson-disk thinning keeps neighbours apart (pure random sampling of 600
  // points would put some pairs ~10x closer than the median).
  const std::vector<double> nn = sorted_neighbour_distances(a.points);
  const double median = nn[nn.size() / 2];
  EXPECT_GT(nn.front(), 0.35 * median);
  const double hex = std::sqrt(6.0 / (std::sqrt(3.0) / 2 * 600));  // hexagonal packing
  EXPECT_GT(median, 0.6 * hex);
  EXPECT_LT(median, 1.0 * hex);
}

TEST(CloudMesh, SampleMeshBySpacing) {
  TempDir dir;
  const Mesh m = read_mesh(dir.write("cube.obj", kCubeObj));
  SamplingParams sp;
  sp.spacing = 0.1;
  const Cloud c = sample_mesh(m, sp, "cube.obj");
  EXPECT_GT(c.points.size(), 200u);
  const std::vector<double> nn = sorted_neighbour_distances(c.points);
  EXPECT_NEAR(nn[nn.size() / 2], 0.1, 0.015);  // neighbours about `spacing` apart
  sp.spacing = 1e-6;
  EXPECT_GRASPMAP_ERROR(sample_mesh(m, sp, "cube.obj"), "cube.obj: ", "spacing too small");
  EXPECT_GRASPMAP_ERROR(sample_mesh(Mesh{}, {}, "none.obj"), "none.obj: ", "no faces");
}

TEST(CloudMesh, ReadObjectFileSamplesMeshesOnly) {
  TempDir dir;
  SamplingParams sp;
  sp.point_count = 200;
  const Cloud c = read_object_file(dir.write("cube.obj", kCubeObj), sp);
  EXPECT_TRUE(c.from_mesh);
  EXPECT_EQ(c.points.size(), 200u);
  const Cloud x = read_object_file(dir.write("p.xyz", "1 2 3\n"), sp);
  EXPECT_FALSE(x.from_mesh);
  EXPECT_EQ(x.points.size(), 1u);
}

// Tetrahedron (0,0,0) (1,0,0) (0,1,0) (0,0,1), outward winding.
const float kTet[4][3][3] = {{{0, 0, 0}, {0, 1, 0}, {1, 0, 0}},
                             {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}},
                             {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}},
                             {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};

TEST(CloudMesh, StlAsciiAndBinaryMergeVertices) {
  TempDir dir;
  std::string ascii = "solid tet\n";
  std::string binary = "solid but actually binary";
  binary.resize(80, ' ');
  append_bytes(binary, std::uint32_t(4));
  for (const auto& tri : kTet) {
    ascii += "  facet normal 0 0 0\n    outer loop\n";
    for (int k = 0; k < 12; ++k) append_bytes(binary, k < 3 ? 0.0f : tri[(k - 3) / 3][(k - 3) % 3]);
    for (const auto& v : tri)
      ascii += "      vertex " + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " +
               std::to_string(v[2]) + "\n";
    ascii += "    endloop\n  endfacet\n";
    append_bytes(binary, std::uint16_t(0));
  }
  ascii += "endsolid tet\n";
  for (const std::string& file : {dir.write("a.stl", ascii), dir.write("b.stl", binary)}) {
    const Mesh m = read_mesh(file);
    ASSERT_EQ(m.vertices.size(), 4u) << file;
    ASSERT_EQ(m.faces.size(), 4u) << file;
    expect_near(m.vertices[size_t(m.faces[3][2])], V3(0, 0, 1));
    SamplingParams sp;
    sp.point_count = 100;
    const Cloud c = sample_mesh(m, sp, file);
    for (std::size_t i = 0; i < c.points.size(); ++i)  // outward: away from the inside point
      EXPECT_GT(c.normals[i].dot(c.points[i] - V3(0.2, 0.2, 0.2)), 0);
  }
  EXPECT_GRASPMAP_ERROR(read_mesh(dir.write("c.stl", binary.substr(0, 84 + 50 * 3))),
                        "c.stl: ", "4 triangles", "file has 234 bytes");
  EXPECT_GRASPMAP_ERROR(read_mesh(dir.write("d.stl", "tiny")), "d.stl: ", "not an STL");
  EXPECT_GRASPMAP_ERROR(read_mesh(dir.write("e.stl", "solid x\nendsolid x\n")), "e.stl: ", "no faces");
  EXPECT_GRASPMAP_ERROR(
      read_mesh(dir.write("f.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 1 2\n")),
      "f.stl: ", "line 4", "3 coordinates");
  // A NaN vertex is not merged into a finite one (NaN breaks the merge's ordering): it is refused.
  std::string with_nan = binary;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(with_nan.data() + 84 + 50 * 2 + 12 + 12 + 4, &nan, 4);  // triangle 2, vertex 1, y
  EXPECT_GRASPMAP_ERROR(read_mesh(dir.write("g.stl", with_nan)), "g.stl: ", "vertex", "not finite");
}

TEST(CloudMesh, OffFiles) {
  TempDir dir;
  const Mesh m = read_mesh(dir.write("t.off",
                                     "OFF\n# tetra\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1 255 0 0\n"
                                     "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3 0.5 0.5 0.5\n"));
  ASSERT_EQ(m.vertices.size(), 4u);
  ASSERT_EQ(m.faces.size(), 4u);
  EXPECT_EQ(m.faces[3], Eigen::Vector3i(1, 2, 3));
  const Mesh q = read_mesh(dir.write("q.off", "OFF 4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n"));
  EXPECT_EQ(q.faces.size(), 2u);
  EXPECT_GRASPMAP_ERROR(read_mesh(dir.write("r.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")),
                        "r.off: ", "line 6", "index 7 out of range");
  EXPECT_GRASPMAP_ERROR(read_mesh(dir.write("s.off", "OFF\n1200 1 0\n0 0 0\n")),
                        "s.off: ", "truncated: expected 1200 vertices, file ends after 1");
  EXPECT_GRASPMAP_ERROR(read_mesh(dir.write("u.off", "OFX\n")), "u.off: ", "not an OFF file");
}

TEST(CloudMesh, MalformedObj) {
  TempDir dir;
  EXPECT_GRASPMAP_ERROR(read_mesh(dir.write("v.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n")), "v.obj: ", "no faces");
  EXPECT_GRASPMAP_ERROR(read_mesh(dir.write("i.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n")),
                        "i.obj: ", "line 4", "index 4 out of range");
  EXPECT_GRASPMAP_ERROR(read_mesh(dir.write("n.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n")),
                        "n.obj: ", "index -4 out of range");
  EXPECT_GRASPMAP_ERROR(read_mesh(dir.write("z.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n")),
                        "z.obj: ", "bad face vertex reference '0'");
  EXPECT_GRASPMAP_ERROR(read_mesh(dir.write("c.obj", "v 0 zero 0\n")), "c.obj: ", "line 1", "'zero'");
}

// ---------------------------------------------------------------------------------- robustness

// Every prefix and many byte corruptions of valid files either read or throw graspmap::Error.
TEST(CloudRobustness, TruncatedAndCorruptedFilesOnlyThrowError) {
  TempDir dir;
  const std::pair<const char*, std::string> files[] = {
      {"f.pcd", organised_binary_pcd(false)},
      {"g.pcd", compressed_pcd(30)},
      {"h.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 6\n"},
      {"f.ply", binary_ply(false)},
      {"g.ply", binary_ply(true)},
      {"f.obj", kCubeObj},
      {"f.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 1\n3 0 1 2\n3 0 2 3\n"},
      {"f.xyz", "1 2 3 0 0 1\n4 5 6 0 1 0\n"},
      {"f.stl",
       "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
       "endloop\nendfacet\nendsolid t\n"}};
  std::mt19937 rng(7);
  SamplingParams sp;
  sp.point_count = 20;
  for (const auto& [name, bytes] : files) {
    ASSERT_NO_THROW(read_object_file(dir.write(name, bytes), sp)) << name;
    for (std::size_t len = 0; len < bytes.size(); len += 1 + len / 64) {
      const std::string path = dir.write(name, bytes.substr(0, len));
      try {
        read_object_file(path, sp);
      } catch (const Error&) {
      }
    }
    for (int trial = 0; trial < 300; ++trial) {
      std::string bad = bytes;
      for (int k = 0; k < 3; ++k) bad[rng() % bad.size()] = char(rng());
      const std::string path = dir.write(name, bad);
      try {
        read_object_file(path, sp);
      } catch (const Error&) {
      }
    }
  }
}

// ---------------------------------------------------------------------------------- real data

TEST(CloudRealData, PclAndGpdClouds) {
  const auto dir = test::shared_data() / "clouds";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "real data folder " << dir << " is absent";
  struct Expect {
    const char* file;
    std::size_t points;
    bool normals;
  };
  // Valid (finite) point counts as listed in ../shared/data/MANIFEST.tsv.
  const Expect expected[] = {{"pcl/bun0.pcd", 397, true},
                             {"pcl/milk.pcd", 13704, false},
                             {"pcl/milk_color.pcd", 13704, false},
                             {"pcl/milk_cartoon_all_small_clorox.pcd", 241407, false},
                             {"pcl/table_scene_mug_stereo_textured.pcd", 209280, false},
                             {"gpd/table_mug.pcd", 104444, false}};
  std::set<std::string> seen;
  for (const Expect& e : expected) {
    const std::string path = (dir / e.file).string();
    seen.insert(path);
    const Cloud c = read_cloud(path);
    EXPECT_EQ(c.points.size(), e.points) << path;
    EXPECT_EQ(c.normals.size(), e.normals ? e.points : 0u) << path;
    EXPECT_TRUE(c.viewpoint.has_value()) << path;
    for (const auto& p : c.points) ASSERT_TRUE(p.allFinite() && p.norm() < 10) << path;
  }
  // table_scene: extent from the manifest.
  const Cloud t = read_cloud((dir / "pcl/table_scene_mug_stereo_textured.pcd").string());
  V3 lo = t.points[0], hi = t.points[0];
  for (const auto& p : t.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  expect_near(hi - lo, V3(1.1716, 0.69, 1.9027), 2e-3);
  // Every cloud file present reads without error.
  for (const char* sub : {"pcl", "gpd"})
    for (const auto& entry : std::filesystem::directory_iterator(dir / sub))
      if (!seen.count(entry.path().string())) {
        EXPECT_NO_THROW(read_cloud(entry.path().string()));
      }
}

TEST(CloudRealData, YcbMeshes) {
  const auto dir = test::shared_data() / "objects";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "real data folder " << dir << " is absent";
  const std::string obj = (dir / "003_cracker_box/cracker_box_visual.obj").string();
  const Mesh box = read_mesh(obj);
  EXPECT_EQ(box.vertices.size(), 8194u);
  EXPECT_EQ(box.faces.size(), 16384u);
  SamplingParams sp;
  sp.point_count = 3000;
  const Cloud c = read_object_file(obj, sp);
  ASSERT_EQ(c.points.size(), 3000u);
  V3 centre = V3::Zero();
  for (const auto& p : c.points) centre += p;
  centre /= double(c.points.size());
  std::size_t outward = 0;  // a box is convex: normals point away from its centre
  for (std::size_t i = 0; i < c.points.size(); ++i) outward += c.normals[i].dot(c.points[i] - centre) > 0;
  EXPECT_GT(outward, 0.97 * double(c.points.size()));

  const std::string ply = (dir / "011_banana/original_ycb_frame/nontextured.ply").string();
  EXPECT_TRUE(is_mesh_file(ply));
  const Mesh banana = read_mesh(ply);
  EXPECT_EQ(banana.vertices.size(), 8194u);
  EXPECT_EQ(banana.faces.size(), 16384u);
  const Cloud bc = read_cloud(ply);  // the vertices, with their nx ny nz
  EXPECT_EQ(bc.points.size(), 8194u);
  EXPECT_EQ(bc.normals.size(), 8194u);
  const Mesh can = read_mesh((dir / "002_master_chef_can/002_master_chef_can_converted.ply").string());
  EXPECT_EQ(can.vertices.size(), 11989u);
  EXPECT_EQ(can.faces.size(), 16384u);
}

}  // namespace
}  // namespace graspmap

namespace graspmap {
namespace {

// make_cloud: the readers' cleaning, for clouds that come from memory.
TEST(MakeCloud, DropsNonFinitePointsAndNormalisesNormals) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Cloud c = make_cloud({{0, 0, 0}, {nan, 0, 0}, {1, 2, 3}}, {{0, 0, 2}, {1, 0, 0}, {3, 0, 4}}, "mem");
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.points[1], Eigen::Vector3d(1, 2, 3));
  ASSERT_EQ(c.normals.size(), 2u);
  EXPECT_EQ(c.normals[0], Eigen::Vector3d(0, 0, 1));
  EXPECT_NEAR(c.normals[1].norm(), 1.0, 1e-15);
  EXPECT_EQ(c.source, "mem");
  // One zero normal drops them all (a cloud has normals for every point or none).
  EXPECT_TRUE(make_cloud({{0, 0, 0}, {1, 0, 0}}, {{0, 0, 1}, {0, 0, 0}}, "mem").normals.empty());
  EXPECT_GRASPMAP_ERROR(make_cloud({{nan, 0, 0}}, {}, "mem"), "mem: no finite points");
}

}  // namespace
}  // namespace graspmap
