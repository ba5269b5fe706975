// The text names of the map's enums, as the HDF5 file (docs/map-format.md) and the CLI print them.
#include "graspmap/map_io.hpp"

namespace graspmap {

const char* to_string(ScanMethod method) { return method == ScanMethod::Volume ? "volume" : "surface"; }

const char* to_string(Observation observation) {
  switch (observation) {
    case Observation::Complete:
      return "complete";
    case Observation::SingleView:
      return "single_view";
    case Observation::NotComputed:
      return "not_computed";
    case Observation::Unknown:
      break;
  }
  return "";
}

std::optional<ScanMethod> parse_scan_method(std::string_view text) {
  for (ScanMethod m : {ScanMethod::Surface, ScanMethod::Volume})
    if (text == to_string(m)) return m;
  return std::nullopt;
}

std::optional<Observation> parse_observation(std::string_view text) {
  for (Observation o : {Observation::Complete, Observation::SingleView, Observation::NotComputed})
    if (text == to_string(o)) return o;
  return std::nullopt;
}

}  // namespace graspmap
