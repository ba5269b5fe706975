#pragma once
// Point-set helpers shared by the object geometry builders (src/physics/physics_geometry.cpp,
// src/physics/physics_decompose.cpp). Private to the library.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace graspmap::physics {

/// Hash of an integer grid cell, for std::unordered_map keyed by Eigen::Vector3i.
struct KeyHash {
  std::size_t operator()(const Eigen::Vector3i& k) const {
    return std::size_t(k.x()) * 73856093u ^ std::size_t(k.y()) * 19349663u ^ std::size_t(k.z()) * 83492791u;
  }
};
struct KeyEq {
  bool operator()(const Eigen::Vector3i& a, const Eigen::Vector3i& b) const { return a == b; }
};

/// Greedy thinning in input order: a point is kept unless a kept point lies nearer than
/// `spacing` (hash grid of cell `spacing`). Returns the kept indices.
std::vector<std::size_t> thin_points(const std::vector<Eigen::Vector3d>& points, double spacing);

}  // namespace graspmap::physics
