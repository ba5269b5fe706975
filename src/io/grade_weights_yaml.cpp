// The grade weights file (config/grade-weights.yaml holds the defaults).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "graspmap/error.hpp"
#include "graspmap/grade_weights_io.hpp"
#include "graspmap/input_file.hpp"

namespace graspmap {

GradeWeights load_grade_weights(const std::string& path) {
  const std::string text = read_input_file(path);  // a regular file: no hang on a FIFO or device
  YAML::Node root;
  try {
    root = YAML::Load(text);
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
    if (!std::isfinite(total))
      throw Error(path + ": field 'weights." + key + "': " + kv.second.as<std::string>() +
                  " makes the weights' sum overflow (only their ratios matter: scale them down)");
  }
  if (!(total > 0)) throw Error(path + ": field 'weights': at least one weight must be > 0");
  return g;
}

}  // namespace graspmap
