// The common last step of every way a cloud enters the library (file readers, the Python
// module): non-finite points dropped, normals normalised or dropped.
#include <cmath>

#include "common/messages.hpp"
#include "graspmap/cloud.hpp"

namespace graspmap {

Cloud make_cloud(std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> normals,
                 const std::string& file) {
  const bool has_normals = !normals.empty() && normals.size() == points.size();
  bool normals_ok = has_normals;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) continue;
    points[kept] = points[i];
    if (has_normals) {
      const double len = normals[i].norm();
      if (std::isfinite(len) && len > 1e-12)
        normals[kept] = normals[i] / len;
      else
        normals_ok = false;
    }
    ++kept;
  }
  if (kept == 0) detail::fail(file, "no finite points");
  points.resize(kept);
  Cloud cloud;
  cloud.points = std::move(points);
  if (normals_ok) {
    normals.resize(kept);
    cloud.normals = std::move(normals);
  }
  cloud.source = file;
  return cloud;
}

}  // namespace graspmap
