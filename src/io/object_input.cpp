#include "graspmap/object_input.hpp"
#include "graspmap/cloud_io.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "graspmap/error.hpp"

namespace graspmap {

ObjectModel load_object(const std::string& path, const ObjectInputParams& params, const ProgressFn& progress,
                        const WarningFn& warning) {
  check(params);
  Cloud cloud = read_object_file(path, params.sampling, progress);
  cloud.source = path;
  return prepare_object(std::move(cloud), params, progress, warning);
}

void parse_support(const std::string& text, SupportParams& support, const std::string& what) {
  const auto number = [&](const std::string& part) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (part.empty() || used != part.size() || !std::isfinite(v))
      throw Error(what + ": expected auto, none, z=H or plane=a,b,c,d, got '" + text + "'");
    return v;
  };
  if (text == "auto") {
    support.mode = SupportMode::Auto;
  } else if (text == "none") {
    support.mode = SupportMode::None;
  } else if (text.rfind("z=", 0) == 0) {
    support.mode = SupportMode::Height;
    support.height = number(text.substr(2));
  } else if (text.rfind("plane=", 0) == 0) {
    support.mode = SupportMode::Plane;
    std::stringstream in(text.substr(6));
    std::string part;
    int n = 0;
    while (std::getline(in, part, ',')) {
      if (n == 4) number("");  // a fifth number
      support.plane[n++] = number(part);
    }
    if (n != 4) number("");
  } else {
    number("");
  }
}

}  // namespace graspmap
