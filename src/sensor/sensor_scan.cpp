// scan_mesh: a pinhole depth camera ray-cast against a triangle mesh with Embree 3, plus the
// view helpers (look_at, views_on_sphere). The noise model itself is in sensor_noise.cpp.
// Rays are traced one per pixel (two with lateral noise) with rtcIntersect1, rows in parallel;
// each row has its own random stream (seeded from the noise seed and the row), consumed in pixel
// order with a fixed number of draws per pixel, so the result does not depend on thread timing.
// Hits are refined in double precision against the hit triangle, so noise-free depths are exact
// to double rounding, not to Embree's float.
#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include "common/parameter_check.hpp"
#include "graspmap/cloud_io.hpp"
#include "graspmap/error.hpp"
#include "graspmap/sensor.hpp"

namespace graspmap {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMaxPixels = 1e8;
constexpr double kMaxFocal = 1e7;      // px
constexpr double kMaxPrincipal = 1e6;  // px

void require_camera(bool ok, const char* field, const char* what, double got) {
  require_parameter(ok, "CameraIntrinsics", field, what, got);
}

const char* embree_error_name(RTCError e) {
  switch (e) {
    case RTC_ERROR_NONE:
      return "no error";
    case RTC_ERROR_UNKNOWN:
      return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
  }
  return "unknown error";
}

/// Throws graspmap::Error when the device reports an error after `step`.
void check_embree(RTCDevice device, const char* step) {
  const RTCError e = rtcGetDeviceError(device);
  if (e != RTC_ERROR_NONE)
    throw Error(std::string("scan: Embree failed in ") + step + ": " + embree_error_name(e));
}

struct DeviceDeleter {
  void operator()(RTCDeviceTy* d) const { rtcReleaseDevice(d); }
};
struct SceneDeleter {
  void operator()(RTCSceneTy* s) const { rtcReleaseScene(s); }
};
struct GeometryDeleter {
  void operator()(RTCGeometryTy* g) const { rtcReleaseGeometry(g); }
};

/// The mesh as an Embree scene (float vertices, uint32 triangles); released with the object.
class RayScene {
 public:
  explicit RayScene(const Mesh& mesh) : mesh_(mesh) {
    if (mesh.faces.empty()) throw Error("scan: mesh has no faces");
    if (mesh.vertices.size() >= std::numeric_limits<std::uint32_t>::max())
      throw Error("scan: mesh has too many vertices (" + std::to_string(mesh.vertices.size()) + ")");
    const long long nv = static_cast<long long>(mesh.vertices.size());
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
      if (!mesh.vertices[i].allFinite())
        throw Error("scan: mesh vertex " + std::to_string(i) + " is not finite");
    for (std::size_t f = 0; f < mesh.faces.size(); ++f)
      for (int k = 0; k < 3; ++k)
        if (mesh.faces[f][k] < 0 || mesh.faces[f][k] >= nv)
          throw Error("scan: mesh face " + std::to_string(f) + " has vertex index " +
                      std::to_string(mesh.faces[f][k]) + ", mesh has " + std::to_string(nv) + " vertices");

    device_.reset(rtcNewDevice(nullptr));
    if (!device_) {
      check_embree(nullptr, "rtcNewDevice");
      throw Error("scan: Embree failed in rtcNewDevice: no device");
    }
    scene_.reset(rtcNewScene(device_.get()));
    check_embree(device_.get(), "rtcNewScene");
    std::unique_ptr<RTCGeometryTy, GeometryDeleter> geom(
        rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_TRIANGLE));
    check_embree(device_.get(), "rtcNewGeometry");
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertices.size()));
    check_embree(device_.get(), "rtcSetNewGeometryBuffer (vertices)");
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
      for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(mesh.vertices[i][k]);
    auto* t = static_cast<std::uint32_t*>(rtcSetNewGeometryBuffer(geom.get(), RTC_BUFFER_TYPE_INDEX, 0,
                                                                  RTC_FORMAT_UINT3, 3 * sizeof(std::uint32_t),
                                                                  mesh.faces.size()));
    check_embree(device_.get(), "rtcSetNewGeometryBuffer (triangles)");
    for (std::size_t f = 0; f < mesh.faces.size(); ++f)
      for (int k = 0; k < 3; ++k) t[3 * f + k] = static_cast<std::uint32_t>(mesh.faces[f][k]);
    rtcCommitGeometry(geom.get());
    check_embree(device_.get(), "rtcCommitGeometry");
    rtcAttachGeometry(scene_.get(), geom.get());
    check_embree(device_.get(), "rtcAttachGeometry");
    rtcCommitScene(scene_.get());
    check_embree(device_.get(), "rtcCommitScene");
  }

  struct Hit {
    bool hit = false;
    double t = 0;            ///< ray parameter (the direction is not normalised)
    Eigen::Vector3d normal;  ///< unit, facing the ray origin
    double incidence = 0;    ///< angle between −direction and the normal, rad
  };

  /// First hit along o + t d, t > 0. Thread-safe.
  Hit trace(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh;
    rh.ray.org_x = float(o.x());
    rh.ray.org_y = float(o.y());
    rh.ray.org_z = float(o.z());
    rh.ray.dir_x = float(d.x());
    rh.ray.dir_y = float(d.y());
    rh.ray.dir_z = float(d.z());
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.time = 0.0f;
    rh.ray.mask = 0xFFFFFFFFu;  // Debian's Embree is built with ray masks: 0 would never hit
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_.get(), &context, &rh);
    Hit out;
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return out;
    const Eigen::Vector3i& f = mesh_.faces[rh.hit.primID];
    const Eigen::Vector3d& a = mesh_.vertices[std::size_t(f[0])];
    const Eigen::Vector3d n =
        (mesh_.vertices[std::size_t(f[1])] - a).cross(mesh_.vertices[std::size_t(f[2])] - a);
    const double nd = n.dot(d);
    const double nn = n.norm();
    double t = double(rh.ray.tfar);
    // Refine in double against the triangle's plane (unless the triangle is degenerate or the
    // ray grazes it, where Embree's float answer is as good as it gets).
    if (nn > 0 && std::abs(nd) > 1e-12 * nn * d.norm()) {
      const double tr = n.dot(a - o) / nd;
      if (tr > 0 && std::abs(tr - t) <= 1e-4 * std::max(1.0, t)) t = tr;
    }
    Eigen::Vector3d normal = nn > 0 ? Eigen::Vector3d(n / nn)
                                    : Eigen::Vector3d(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z).normalized();
    if (normal.dot(d) > 0) normal = -normal;
    out.hit = true;
    out.t = t;
    out.normal = normal;
    out.incidence = std::acos(std::clamp(-normal.dot(d.normalized()), 0.0, 1.0));
    return out;
  }

 private:
  const Mesh& mesh_;
  std::unique_ptr<RTCDeviceTy, DeviceDeleter> device_;
  std::unique_ptr<RTCSceneTy, SceneDeleter> scene_;
};

/// SplitMix64, to turn (seed, row) into well-separated stream seeds.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Standard normals by Box–Muller from a mt19937_64 (portable: no std::normal_distribution).
class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : rng_(seed) {}
  /// Two independent N(0, 1) values from exactly two 64-bit draws.
  std::pair<double, double> pair() {
    const double u1 = (double((rng_() >> 11) + 1)) * 0x1.0p-53;  // (0, 1]
    const double u2 = double(rng_() >> 11) * 0x1.0p-53;          // [0, 1)
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double phi = 2.0 * std::numbers::pi * u2;
    return {r * std::cos(phi), r * std::sin(phi)};
  }

 private:
  std::mt19937_64 rng_;
};

void validate_view(const View& view) {
  const Eigen::Matrix3d r = view.world_from_camera.linear();
  if (!view.world_from_camera.matrix().allFinite()) throw Error("scan: view: pose is not finite");
  if (!(r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || r.determinant() < 0)
    throw Error("scan: view: world_from_camera rotation is not a proper rotation");
}

DepthScan scan_with(const RayScene& scene, const View& view, const CameraIntrinsics& cam,
                    const SensorNoise& noise) {
  validate_view(view);
  const int w = cam.width, h = cam.height;
  const std::size_t n = std::size_t(w) * std::size_t(h);
  DepthScan out;
  out.width = w;
  out.height = h;
  out.view = view;
  out.cloud.points.assign(n, Eigen::Vector3d::Constant(kNaN));
  out.cloud.normals.assign(n, Eigen::Vector3d::Constant(kNaN));
  out.cloud.viewpoint = view.origin();
  out.cloud.source = "scan";
  const Eigen::Matrix3d rot = view.world_from_camera.linear();
  const Eigen::Vector3d o = view.origin();
  const bool noisy = noise.enabled;
  const bool lateral = noisy && (noise.lateral_px > 0 || noise.lateral_angle_px > 0);

  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    for (int v = rows.begin(); v < rows.end(); ++v) {
      Gaussian g(splitmix64(noise.seed ^ splitmix64(std::uint64_t(v) + 0x5EED)));
      for (int u = 0; u < w; ++u) {
        // Fixed consumption per pixel: 4 draws, used or not.
        const auto [gu, gv] = g.pair();
        const auto [gz, unused] = g.pair();
        (void)unused;
        const Eigen::Vector3d d_centre =
            rot * Eigen::Vector3d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
        RayScene::Hit hit = scene.trace(o, d_centre);
        Eigen::Vector3d d = d_centre;
        if (lateral) {
          const double s = lateral_noise_sigma_px(noise, hit.hit ? hit.incidence : 0.0);
          d = rot * Eigen::Vector3d((u + s * gu - cam.cx) / cam.fx, (v + s * gv - cam.cy) / cam.fy, 1.0);
          hit = scene.trace(o, d);
        }
        if (!hit.hit) continue;
        const double z = hit.t;  // d has camera-z 1, so t is the depth
        if (z < cam.min_depth || z > cam.max_depth) continue;
        double z_measured = z;
        if (noisy) {
          if (hit.incidence > noise.max_incidence) continue;
          z_measured = z + axial_noise_sigma(noise, z, hit.incidence) * gz;
          z_measured = quantise_depth(noise, z_measured, cam.fx);
          if (!(z_measured > 0)) continue;
        }
        const std::size_t i = std::size_t(v) * std::size_t(w) + std::size_t(u);
        out.cloud.points[i] = o + z_measured * d_centre;
        out.cloud.normals[i] = hit.normal;
      }
    }
  });
  return out;
}

}  // namespace

void CameraIntrinsics::validate() const {
  require_camera(width > 0, "width", "> 0", width);
  require_camera(height > 0, "height", "> 0", height);
  require_camera(double(width) * double(height) <= kMaxPixels, "width * height", "<= 1e8",
                 double(width) * double(height));
  // Bounds that keep every ray direction finite: (u - cx) / fx for a pixel u of the image.
  require_camera(fx >= 1 && fx <= kMaxFocal, "fx", "within [1, 1e7] px", fx);
  require_camera(fy >= 1 && fy <= kMaxFocal, "fy", "within [1, 1e7] px", fy);
  require_camera(std::abs(cx) <= kMaxPrincipal, "cx", "within [-1e6, 1e6] px", cx);
  require_camera(std::abs(cy) <= kMaxPrincipal, "cy", "within [-1e6, 1e6] px", cy);
  require_camera(std::isfinite(min_depth) && min_depth >= 0, "min_depth", "finite and >= 0", min_depth);
  require_camera(std::isfinite(max_depth) && max_depth > min_depth, "max_depth", "finite and > min_depth",
                 max_depth);
}

View look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  if (!eye.allFinite() || !target.allFinite() || !up.allFinite())
    throw Error("look_at: eye, target and up must be finite");
  const Eigen::Vector3d fwd = target - eye;
  if (!(fwd.norm() > 0)) throw Error("look_at: eye and target coincide");
  const Eigen::Vector3d z = fwd.normalized();
  Eigen::Vector3d up_used = up;
  for (const Eigen::Vector3d& candidate :
       {up, Eigen::Vector3d(Eigen::Vector3d::UnitY()), Eigen::Vector3d(Eigen::Vector3d::UnitX())}) {
    if (candidate.norm() > 0 && candidate.normalized().cross(z).norm() > 1e-6) {
      up_used = candidate.normalized();
      break;
    }
  }
  const Eigen::Vector3d y = -(up_used - up_used.dot(z) * z).normalized();  // image down
  const Eigen::Vector3d x = y.cross(z);                                    // image right
  View view;
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  view.world_from_camera.linear() = r;
  view.world_from_camera.translation() = eye;
  return view;
}

View view_from_direction(const Eigen::Vector3d& direction, double distance, const Eigen::Vector3d& target) {
  if (!direction.allFinite() || !(direction.norm() > 0))
    throw Error("view_from_direction::direction: must be a finite non-zero vector");
  if (!std::isfinite(distance) || !(distance > 0))
    throw Error("view_from_direction::distance: must be finite and > 0, got " + format_parameter(distance));
  return look_at(target + distance * direction.normalized(), target);
}

std::vector<View> views_on_sphere(int n, double distance, const Eigen::Vector3d& target) {
  if (n < 1) throw Error("views_on_sphere::count: must be >= 1, got " + std::to_string(n));
  std::vector<View> views;
  views.reserve(std::size_t(n));
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * i;
    views.push_back(view_from_direction({r * std::cos(phi), r * std::sin(phi), z}, distance, target));
  }
  return views;
}

std::size_t DepthScan::valid_count() const {
  std::size_t c = 0;
  for (const auto& p : cloud.points) c += p.allFinite() ? 1 : 0;
  return c;
}

DepthScan scan_mesh(const Mesh& mesh, const View& view, const CameraIntrinsics& camera,
                    const SensorNoise& noise) {
  camera.validate();
  if (noise.enabled) noise.validate();
  const RayScene scene(mesh);
  return scan_with(scene, view, camera, noise);
}

DepthScan scan_mesh(const Mesh& mesh, const View& view, const ScanOptions& options) {
  return scan_mesh(mesh, view, options.camera, options.noise);
}

std::vector<DepthScan> scan_mesh(const Mesh& mesh, const std::vector<View>& views,
                                 const ScanOptions& options) {
  options.camera.validate();
  if (options.noise.enabled) options.noise.validate();
  const RayScene scene(mesh);
  std::vector<DepthScan> scans;
  scans.reserve(views.size());
  for (std::size_t i = 0; i < views.size(); ++i) {
    SensorNoise noise = options.noise;
    noise.seed += i;
    scans.push_back(scan_with(scene, views[i], options.camera, noise));
  }
  return scans;
}

Cloud finite_cloud(const DepthScan& scan) {
  Cloud out;
  out.viewpoint = scan.cloud.viewpoint;
  out.source = scan.cloud.source;
  const bool with_normals = scan.cloud.normals.size() == scan.cloud.points.size();
  for (std::size_t i = 0; i < scan.cloud.points.size(); ++i) {
    if (!scan.cloud.points[i].allFinite()) continue;
    out.points.push_back(scan.cloud.points[i]);
    if (with_normals) out.normals.push_back(scan.cloud.normals[i]);
  }
  return out;
}

void write_pcd(const DepthScan& scan, const std::string& path, const PcdWriteOptions& options) {
  write_pcd(scan.cloud, scan.width, scan.height, path, options);
}

}  // namespace graspmap
