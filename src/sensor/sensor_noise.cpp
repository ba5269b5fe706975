// The structured-light noise model of include/graspmap/sensor.hpp (docs/sensor.md): axial and
// lateral noise after Nguyen, Izadi & Lovell (3DIMPVT 2012), disparity quantisation after
// Khoshelham & Oude Elberink (Sensors 2012), and the parameter checks.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "common/parameter_check.hpp"
#include "graspmap/error.hpp"
#include "graspmap/sensor.hpp"

namespace graspmap {
namespace {

void require(bool ok, const char* field, const char* what, double got) {
  require_parameter(ok, "SensorNoise", field, what, got);
}

/// θ / (π/2 − θ), the incidence factor of both Nguyen terms (θ clamped just below π/2).
double angle_ratio(double incidence) {
  const double half_pi = std::numbers::pi / 2;
  const double theta = std::clamp(std::abs(incidence), 0.0, half_pi - 1e-6);
  return theta / (half_pi - theta);
}

}  // namespace

void SensorNoise::validate() const {
  const auto nonneg = [](double v) { return std::isfinite(v) && v >= 0; };
  require(nonneg(axial_a), "axial_a", "finite and >= 0", axial_a);
  require(nonneg(axial_b), "axial_b", "finite and >= 0", axial_b);
  require(std::isfinite(axial_z0), "axial_z0", "finite", axial_z0);
  require(nonneg(axial_angle), "axial_angle", "finite and >= 0", axial_angle);
  require(nonneg(lateral_px), "lateral_px", "finite and >= 0", lateral_px);
  require(nonneg(lateral_angle_px), "lateral_angle_px", "finite and >= 0", lateral_angle_px);
  require(nonneg(disparity_step_px), "disparity_step_px", "finite and >= 0", disparity_step_px);
  require(std::isfinite(baseline) && baseline > 0, "baseline", "finite and > 0", baseline);
  require(std::isfinite(max_incidence) && max_incidence > 0 && max_incidence <= std::numbers::pi / 2 + 1e-12,
          "max_incidence", "in (0, pi/2] rad", max_incidence);
}

double axial_noise_sigma(const SensorNoise& noise, double depth, double incidence) {
  const double dz = depth - noise.axial_z0;
  double sigma = noise.axial_a + noise.axial_b * dz * dz;
  if (noise.axial_angle > 0 && depth > 0) {
    const double r = angle_ratio(incidence);
    sigma += noise.axial_angle / std::sqrt(depth) * r * r;
  }
  return sigma;
}

double lateral_noise_sigma_px(const SensorNoise& noise, double incidence) {
  return noise.lateral_px + noise.lateral_angle_px * angle_ratio(incidence);
}

double quantise_depth(const SensorNoise& noise, double depth, double fx) {
  if (noise.disparity_step_px <= 0 || !(depth > 0)) return depth;
  const double fb = fx * noise.baseline;
  const double steps = std::round(fb / depth / noise.disparity_step_px);
  if (steps < 1) return fb / noise.disparity_step_px;  // beyond the last disparity level
  return fb / (steps * noise.disparity_step_px);
}

}  // namespace graspmap
