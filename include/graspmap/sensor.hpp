#pragma once
// Sensor simulation: a pinhole depth camera ray-cast (Embree 3) against a mesh, a structured-light
// noise model, and an organised PCD writer. docs/sensor.md describes the model and its constants.
//
// Camera frame (optical frame, as in ROS/OpenCV): origin at the optical centre, z forward along
// the optical axis, x right, y down in the image. Pixel (u, v) — column u, row v, (0, 0) the
// top-left pixel's centre — looks along ((u - cx) / fx, (v - cy) / fy, 1). "Depth" is the
// z coordinate in the camera frame (along the optical axis), not the distance along the ray.
// All lengths in metres, angles in radians (docs/conventions.md).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "graspmap/cloud.hpp"
#include "graspmap/cloud_io.hpp"

namespace graspmap {

/// Pinhole intrinsics and working range. Defaults: a 640×480 RGB-D camera of the RealSense D415 /
/// Kinect v1 class (fx = fy = 615 px, principal point at the image centre).
struct CameraIntrinsics {
  int width = 640;         ///< pixels (> 0)
  int height = 480;        ///< pixels (> 0); width * height ≤ 1e8
  double fx = 615.0;       ///< focal length in pixels, [1, 1e7]
  double fy = 615.0;       ///< focal length in pixels, [1, 1e7]
  double cx = 319.5;       ///< principal point, pixels, [-1e6, 1e6]
  double cy = 239.5;       ///< principal point, pixels, [-1e6, 1e6]
  double min_depth = 0.2;  ///< returns nearer than this (true depth) are missing (≥ 0)
  double max_depth = 3.0;  ///< returns farther than this are missing (> min_depth)

  /// Throws graspmap::Error "CameraIntrinsics::<field>: must be ..., got ..." for a bad value.
  void validate() const;
};

/// Structured-light depth noise (Kinect v1 class). All constants are overridable; `enabled = false`
/// gives the exact ray-cast depths (no noise, no quantisation, no grazing-angle drop).
/// Per pixel, with θ the incidence angle (between the ray and the surface normal) and z the depth:
///   lateral:  the ray is cast through (u + δu, v + δv), δ ~ N(0, σ_L(θ)²) per axis, with
///             σ_L(θ) = lateral_px + lateral_angle_px · θ / (π/2 − θ)          [pixels]
///   axial:    z' = z + N(0, σ_z²),  σ_z = axial_a + axial_b (z − axial_z0)²
///                                     + axial_angle / √z · θ² / (π/2 − θ)²      [metres]
///   quantise: disparity d = fx · baseline / z' rounded to a multiple of disparity_step_px,
///             z'' = fx · baseline / d  (the step in depth is ≈ z² · disparity_step_px / (fx · baseline))
///   drop:     pixels with θ > max_incidence are missing.
/// The point stored for pixel (u, v) lies on that pixel's centre ray at depth z'' (as a real
/// sensor back-projects its depth image). Sources: C. V. Nguyen, S. Izadi, D. Lovell, "Modeling
/// Kinect sensor noise for improved 3D reconstruction and tracking", 3DIMPVT 2012 (σ_z, σ_L);
/// K. Khoshelham, S. O. Elberink, Sensors 12(2), 2012 (disparity quantisation, 1/8 px, b = 7.5 cm).
struct SensorNoise {
  bool enabled = true;
  double axial_a = 0.0012;           ///< m
  double axial_b = 0.0019;           ///< m / m²
  double axial_z0 = 0.4;             ///< m
  double axial_angle = 0.0001;       ///< m·√m, the incidence term of σ_z (0 disables it)
  double lateral_px = 0.8;           ///< px
  double lateral_angle_px = 0.035;   ///< px, the incidence term of σ_L (0 disables it)
  double baseline = 0.075;           ///< projector–camera baseline, m (> 0)
  double disparity_step_px = 0.125;  ///< disparity resolution, px (1/8 px); 0 disables quantisation
  double max_incidence = 75.0 * 3.14159265358979323846 / 180.0;  ///< rad, in (0, π/2]; π/2 keeps all
  std::uint64_t seed = 1;                                        ///< the noise is deterministic for a seed

  /// Throws graspmap::Error "sensor noise: '<field>' must be ..., got ..." for a bad value.
  void validate() const;
};

/// σ_z in metres at true depth `depth` and incidence angle `incidence` (the model above).
double axial_noise_sigma(const SensorNoise& noise, double depth, double incidence);
/// σ_L in pixels at incidence angle `incidence`.
double lateral_noise_sigma_px(const SensorNoise& noise, double incidence);
/// The depth after disparity quantisation (unchanged when disparity_step_px == 0 or depth ≤ 0).
double quantise_depth(const SensorNoise& noise, double depth, double fx);

/// Where the camera is: p_world = world_from_camera * p_camera (camera frame as described above;
/// "world" is the mesh's frame).
struct View {
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  Eigen::Vector3d origin() const { return world_from_camera.translation(); }
  Eigen::Vector3d forward() const { return world_from_camera.linear().col(2); }
};

/// A camera at `eye` whose optical axis passes through `target`, rolled so that `up` points up in
/// the image (−y). When `up` is (nearly) parallel to the viewing direction, +y and then +x are
/// tried instead. Throws graspmap::Error when eye == target or a value is not finite.
View look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
             const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

/// look_at(target + distance * direction / |direction|, target): the camera looks back along
/// `direction` at the target. Throws graspmap::Error for a zero direction or distance ≤ 0.
View view_from_direction(const Eigen::Vector3d& direction, double distance, const Eigen::Vector3d& target);

/// n ≥ 1 views spread evenly on the sphere of radius `distance` around `target` (Fibonacci
/// sphere: view i sits at direction (r cos φ_i, r sin φ_i, z_i), z_i = 1 − (2i + 1)/n,
/// r = √(1 − z_i²), φ_i = i · π(3 − √5)), each looking at `target`. Deterministic.
std::vector<View> views_on_sphere(int n, double distance, const Eigen::Vector3d& target);

/// One depth image as an organised cloud in the mesh frame.
struct DepthScan {
  /// width * height points in row-major pixel order (index = v * width + u), NaN where there is no
  /// return; normals (unit, facing the camera) likewise; viewpoint = the camera origin.
  Cloud cloud;
  int width = 0;
  int height = 0;
  View view;
  std::size_t valid_count() const;  ///< pixels with a return
};

/// Everything one scan needs; the CLI fills it from its options.
struct ScanOptions {
  CameraIntrinsics camera;
  SensorNoise noise;
};

/// Ray-casts the mesh from `view` (Embree 3). Backfaces are seen as well (the mesh need not be
/// closed); a camera inside a closed mesh sees its inside. Throws graspmap::Error for an empty
/// mesh, a bad face index, bad intrinsics or noise values, or an Embree failure.
DepthScan scan_mesh(const Mesh& mesh, const View& view, const CameraIntrinsics& camera,
                    const SensorNoise& noise);
DepthScan scan_mesh(const Mesh& mesh, const View& view, const ScanOptions& options);

/// Several views of one mesh (the acceleration structure is built once). View i uses the noise
/// seed options.noise.seed + i, so views are independent but the whole set is deterministic.
std::vector<DepthScan> scan_mesh(const Mesh& mesh, const std::vector<View>& views,
                                 const ScanOptions& options);

/// The scan's points with a return (normals and viewpoint kept): an unorganised cloud.
Cloud finite_cloud(const DepthScan& scan);

/// An organised scan: WIDTH = scan.width, HEIGHT = scan.height.
void write_pcd(const DepthScan& scan, const std::string& path, const PcdWriteOptions& options = {});

}  // namespace graspmap
