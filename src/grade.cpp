// The grade: a weighted combination of the normalised measures (docs/measures.md, "Grade"),
// and the weights file (config/grade-weights.yaml holds the defaults).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "graspmap/error.hpp"
#include "graspmap/measures.hpp"

namespace graspmap {

double normalised_measure(Measure m, double x) {
  if (!std::isfinite(x)) return 0.0;
  switch (m) {
    case kCentroidDistance: return 1.0 - std::clamp(x, 0.0, 1.0);    // 1 - d / rho
    case kEpsilonL1: return std::clamp(x / 0.2, 0.0, 1.0);            // saturates at 0.2
    case kEpsilonLinf: return std::clamp(x / 1.0, 0.0, 1.0);          // saturates at 1
    case kGwsVolumeL1: return std::clamp(std::cbrt(std::sqrt(std::max(0.0, x))), 0.0, 1.0);  // V^(1/6)
    case kMinSingularValue: return x > 0 ? x / (1.0 + x) : 0.0;
    default: return std::clamp(x, 0.0, 1.0);  // already in [0,1]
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

double combine_grade(const MeasureValues& values, const GradeWeights& weights) {
  double num = 0, den = 0;
  for (int k = 0; k < kMeasureCount; ++k) {
    if (k == kGrade) continue;
    const double w = weights.weights[std::size_t(k)];
    if (!(w > 0) || !std::isfinite(w)) continue;
    num += w * normalised_measure(Measure(k), values[std::size_t(k)]);
    den += w;
  }
  // The weighted mean is gated by the worst finger's alignment (a finger whose force misses the
  // surface normal slips, whatever the grasp's other merits) and by the contacts' nearness to
  // the centroid (the farther out, the more the object's weight turns it in the pads):
  // docs/measures.md, "Grade".
  const double gate = normalised_measure(kAlignmentMin, values[kAlignmentMin]) *
                      normalised_measure(kCentroidDistance, values[kCentroidDistance]);
  return den > 0 ? std::clamp(gate * num / den, 0.0, 1.0) : 0.0;
}

GradeWeights load_grade_weights(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw Error(path + ": cannot read the file");
  } catch (const YAML::Exception& e) {
    throw Error(path + ": invalid YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw Error(path + ": expected a map with the key 'weights'");
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key != "weights") throw Error(path + ": unknown key '" + key + "' (expected 'weights')");
  }
  const YAML::Node w = root["weights"];
  if (!w || !w.IsMap()) throw Error(path + ": field 'weights': expected a map of measure: weight");
  GradeWeights g;
  const auto& names = measure_names();
  double total = 0;
  for (const auto& kv : w) {
    const std::string key = kv.first.as<std::string>();
    const auto it = std::find(names.begin(), names.end(), key);
    if (it == names.end() || it == names.begin()) {
      std::string list;
      for (std::size_t k = 1; k < names.size(); ++k) list += (k > 1 ? ", " : "") + std::string(names[k]);
      throw Error(path + ": field 'weights." + key + "': unknown measure (expected one of " + list + ")");
    }
    double value = 0;
    try {
      if (!kv.second.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "not a scalar");
      value = kv.second.as<double>();
    } catch (const YAML::Exception&) {
      throw Error(path + ": field 'weights." + key + "': expected a number");
    }
    if (!std::isfinite(value) || value < 0)
      throw Error(path + ": field 'weights." + key + "': must be a finite number >= 0, got " +
                  kv.second.as<std::string>());
    g.weights[std::size_t(it - names.begin())] = value;
    total += value;
  }
  if (!(total > 0)) throw Error(path + ": field 'weights': at least one weight must be > 0");
  return g;
}

}  // namespace graspmap
