// The grade: a weighted combination of the normalised measures (docs/measures.md, "Grade").
// The weights file is read by io/grade_weights_yaml.cpp.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "graspmap/error.hpp"
#include "graspmap/measures.hpp"

namespace graspmap {

double normalised_measure(Measure m, double x) {
  if (!std::isfinite(x)) return 0.0;
  switch (m) {
    case kCentroidDistance:
      return 1.0 - std::clamp(x, 0.0, 1.0);  // 1 - d / rho
    case kEpsilonL1:
      return std::clamp(x / 0.2, 0.0, 1.0);  // saturates at 0.2
    case kEpsilonLinf:
      return std::clamp(x / 1.0, 0.0, 1.0);  // saturates at 1
    case kGwsVolumeL1:
      return std::clamp(std::cbrt(std::sqrt(std::max(0.0, x))), 0.0, 1.0);  // V^(1/6)
    case kMinSingularValue:
      return x > 0 ? x / (1.0 + x) : 0.0;
    case kPush:
      return 1.0 - std::clamp(x / 0.02, 0.0, 1.0);  // 0 at a 20 mm push
    case kFrictionLoad:
      return 1.0 - std::clamp(x, 0.0, 1.0);  // 0 where the weight needs all the friction
    default:
      return std::clamp(x, 0.0, 1.0);  // already in [0,1]
  }
}

GradeWeights GradeWeights::defaults() {
  GradeWeights g;
  g.weights[kAlignmentMean] = 0.05;
  g.weights[kAlignmentMin] = 0.15;
  g.weights[kFrictionCone] = 0.0;  // a requirement of every kept grasp (AcceptanceParams)
  g.weights[kCentroidDistance] = 0.40;
  g.weights[kPolygonArea] = 0.20;
  g.weights[kPolygonShape] = 0.10;
  g.weights[kSupport] = 0.10;
  return g;
}

std::string GradeWeights::problem() const {
  double total = 0;
  for (int k = 0; k < kMeasureCount; ++k) {
    const double w = weights[std::size_t(k)];
    if (!std::isfinite(w) || w < 0) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.17g", w);
      return "'" + std::string(measure_names()[std::size_t(k)]) + "' must be finite and >= 0, got " + buf;
    }
    total += w;
  }
  if (!std::isfinite(total)) return "the weights sum to inf (only their ratios matter: scale them down)";
  return "";
}

namespace {

/// The weighted mean of the normalised measures over the weights that are finite and > 0, each
/// divided by `divisor` (1, or the largest weight, which keeps an overflowing sum finite).
void weighted_sum(const MeasureValues& values, const GradeWeights& weights, double divisor, double& num,
                  double& den) {
  num = den = 0;
  for (int k = 0; k < kMeasureCount; ++k) {
    if (k == kGrade) continue;
    const double w = weights.weights[std::size_t(k)];
    if (!(w > 0) || !std::isfinite(w)) continue;
    num += w / divisor * normalised_measure(Measure(k), values[std::size_t(k)]);
    den += w / divisor;
  }
}

}  // namespace

double combine_grade(const MeasureValues& values, const GradeWeights& weights) {
  double num = 0, den = 0;
  weighted_sum(values, weights, 1.0, num, den);
  if (!std::isfinite(den)) {  // finite weights whose sum overflows: only their ratios matter
    double largest = 0;
    for (int k = 0; k < kMeasureCount; ++k)
      if (k != kGrade && std::isfinite(weights.weights[std::size_t(k)]))
        largest = std::max(largest, weights.weights[std::size_t(k)]);
    weighted_sum(values, weights, largest, num, den);
  }
  // The weighted mean is gated by the worst finger's alignment (a finger whose force misses the
  // surface normal slips, whatever the grasp's other merits), by the share of the pads' friction
  // the object's weight needs (the more, the nearer the pads are to slipping) and by the push of
  // coupled jaws (the farther the object is shoved, the less it ends where the map has it):
  // docs/measures.md, "Grade". Without a weight (friction_load 0) or a push the gates are 1.
  const double gate = normalised_measure(kAlignmentMin, values[kAlignmentMin]) *
                      normalised_measure(kFrictionLoad, values[kFrictionLoad]) *
                      normalised_measure(kPush, values[kPush]);
  return den > 0 ? std::clamp(gate * num / den, 0.0, 1.0) : 0.0;
}

}  // namespace graspmap
