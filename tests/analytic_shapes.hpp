#pragma once
// Analytic test objects with exact outward normals, and a parallel-jaw gripper built in code
// (independent of the YAML parser), for the simulation and map tests.
#include <Eigen/Geometry>
#include <cmath>

#include "graspmap/cloud.hpp"
#include "graspmap/gripper.hpp"
#include "graspmap/map_builder.hpp"

namespace graspmap::test {

/// Surface of an axis-aligned box of full sizes `size` centred at `center`, on a grid of `step`.
inline Cloud box_cloud(const Eigen::Vector3d& size, double step,
                       const Eigen::Vector3d& center = Eigen::Vector3d::Zero()) {
  Cloud cloud;
  const Eigen::Vector3d h = 0.5 * size;
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    const int na = int(std::round(size[a] / step)), nb = int(std::round(size[b] / step));
    for (int side = -1; side <= 1; side += 2)
      for (int i = 0; i <= na; ++i)
        for (int j = 0; j <= nb; ++j) {
          Eigen::Vector3d p;
          p[axis] = side * h[axis];
          p[a] = -h[a] + size[a] * i / na;
          p[b] = -h[b] + size[b] * j / nb;
          // skip duplicates on edges: an edge point belongs to the face of the lowest axis
          bool duplicate = false;
          for (int other = 0; other < axis; ++other)
            if (std::abs(std::abs(p[other]) - h[other]) < 1e-12) duplicate = true;
          if (duplicate) continue;
          cloud.points.push_back(center + p);
          Eigen::Vector3d n = Eigen::Vector3d::Zero();
          n[axis] = side;
          cloud.normals.push_back(n);
        }
  }
  cloud.from_mesh = true;
  cloud.source = "box";
  return cloud;
}

/// Sphere of `radius` sampled by a Fibonacci lattice of n points.
inline Cloud sphere_cloud(double radius, int n, const Eigen::Vector3d& center = Eigen::Vector3d::Zero()) {
  Cloud cloud;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1 - z * z), phi = golden * i;
    const Eigen::Vector3d d(r * std::cos(phi), r * std::sin(phi), z);
    cloud.points.push_back(center + radius * d);
    cloud.normals.push_back(d);
  }
  cloud.from_mesh = true;
  cloud.source = "sphere";
  return cloud;
}

/// Closed cylinder along z: side on a ring grid, caps on a square grid clipped to the disc.
inline Cloud cylinder_cloud(double radius, double height, double step) {
  Cloud cloud;
  const int rings = int(std::round(height / step)), around = int(std::round(2 * M_PI * radius / step));
  for (int i = 0; i <= rings; ++i)
    for (int j = 0; j < around; ++j) {
      const double a = 2 * M_PI * j / around;
      cloud.points.emplace_back(radius * std::cos(a), radius * std::sin(a),
                                -0.5 * height + height * i / rings);
      cloud.normals.emplace_back(std::cos(a), std::sin(a), 0);
    }
  for (double x = -radius + step / 2; x < radius; x += step)
    for (double y = -radius + step / 2; y < radius; y += step) {
      if (x * x + y * y > (radius - step / 2) * (radius - step / 2)) continue;
      for (int side = -1; side <= 1; side += 2) {
        cloud.points.emplace_back(x, y, side * 0.5 * height);
        cloud.normals.emplace_back(0, 0, side);
      }
    }
  cloud.from_mesh = true;
  cloud.source = "cylinder";
  return cloud;
}

/// A parallel jaw: faces `aperture` apart when open, closing to 0; pads at the fingertips.
inline GripperModel parallel_gripper(double aperture = 0.085, Closing closing = Closing::Symmetric,
                                     double pad_width = 0.02, double pad_height = 0.02,
                                     double finger_length = 0.05) {
  GripperModel g;
  g.name = "test-parallel";
  g.kind = "parallel";
  g.closing = closing;
  g.palm.center = {0, 0, -0.02};
  g.palm.size = {aperture + 0.03, 0.05, 0.04};
  for (int side = -1; side <= 1; side += 2) {
    Finger f;
    f.pad_center = {side * aperture / 2, 0, finger_length - pad_height / 2};
    f.closing = {-double(side), 0, 0};
    f.travel = aperture / 2;
    f.pad_width = pad_width;
    f.pad_height = pad_height;
    f.pad_thickness = 0.008;
    f.length = finger_length;
    f.link_width = pad_width;
    g.fingers.push_back(f);
  }
  return g;
}

/// Coarse map settings for the analytic box (15 mm voxels, the 72-rotation Hopf grid): quick maps
/// that still have graspable cells.
inline MapParams coarse_box_map_params(ScanMethod method, int threads) {
  MapParams p;
  p.method = method;
  p.resolution = 0.015;
  p.orientations = 72;
  p.threads = threads;
  return p;
}

/// Wrist pose looking down the object's -z axis (wrist z = -object z), finger 1 closing along
/// object +x, wrist origin at `position`.
inline Eigen::Isometry3d top_down_pose(const Eigen::Vector3d& position) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // x -> x, y -> -y, z -> -z (right-handed)
  T.translation() = position;
  return T;
}

}  // namespace graspmap::test
