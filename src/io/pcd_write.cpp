// write_pcd: PCD 0.7 files (ascii or binary, float32 fields), organised or not, with VIEWPOINT,
// written atomically. Readable by graspmap::read_cloud and PCL.
#include <bit>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <string>

#include "graspmap/atomic_file.hpp"
#include "graspmap/cloud_io.hpp"
#include "graspmap/error.hpp"

namespace graspmap {
namespace {

static_assert(std::endian::native == std::endian::little, "PCD binary data is little-endian");

void append_float(std::string& out, float v) {
  if (std::isnan(v)) {
    out += "nan";
    return;
  }
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  out.append(buf, res.ptr);
}

void append_double(std::string& out, double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}

}  // namespace

void write_pcd(const Cloud& cloud, int width, int height, const std::string& path,
               const PcdWriteOptions& options) {
  const std::size_t n = cloud.points.size();
  if (width < 0 || height < 0 || std::size_t(width) * std::size_t(height) != n)
    throw Error(path + ": cannot write PCD: WIDTH " + std::to_string(width) + " x HEIGHT " +
                std::to_string(height) + " does not match " + std::to_string(n) + " points");
  if (!cloud.normals.empty() && cloud.normals.size() != n)
    throw Error(path + ": cannot write PCD: " + std::to_string(cloud.normals.size()) + " normals for " +
                std::to_string(n) + " points");
  const bool normals = options.normals && !cloud.normals.empty();
  const int nf = normals ? 6 : 3;

  std::string out;
  out += "# .PCD v0.7 - Point Cloud Data file format (written by graspmap)\nVERSION 0.7\n";
  out +=
      normals
          ? "FIELDS x y z normal_x normal_y normal_z\nSIZE 4 4 4 4 4 4\nTYPE F F F F F F\nCOUNT 1 1 1 1 1 1\n"
          : "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  out += "WIDTH " + std::to_string(width) + "\nHEIGHT " + std::to_string(height) + "\nVIEWPOINT ";
  const Eigen::Vector3d vp = cloud.viewpoint.value_or(Eigen::Vector3d::Zero());
  for (int k = 0; k < 3; ++k) {
    append_double(out, vp[k]);
    out += ' ';
  }
  out += "1 0 0 0\nPOINTS " + std::to_string(n) + "\nDATA ";
  out += options.binary ? "binary\n" : "ascii\n";

  const auto value = [&](std::size_t i, int f) {
    return float(f < 3 ? cloud.points[i][f] : cloud.normals[i][f - 3]);
  };
  if (options.binary) {
    const std::size_t start = out.size();
    out.resize(start + n * std::size_t(nf) * sizeof(float));
    char* p = out.data() + start;
    for (std::size_t i = 0; i < n; ++i)
      for (int f = 0; f < nf; ++f) {
        const float v = value(i, f);
        std::memcpy(p, &v, sizeof v);  // PCD binary is little-endian, as is every target here
        p += sizeof v;
      }
  } else {
    out.reserve(out.size() + n * std::size_t(nf) * 12);
    for (std::size_t i = 0; i < n; ++i) {
      for (int f = 0; f < nf; ++f) {
        if (f) out += ' ';
        append_float(out, value(i, f));
      }
      out += '\n';
    }
  }
  write_file_atomically(path, out);
}

void write_pcd(const Cloud& cloud, const std::string& path, const PcdWriteOptions& options) {
  if (cloud.points.size() > std::size_t(INT_MAX))
    throw Error(path + ": cannot write PCD: too many points (" + std::to_string(cloud.points.size()) + ")");
  write_pcd(cloud, int(cloud.points.size()), 1, path, options);
}

}  // namespace graspmap
