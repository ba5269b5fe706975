// `graspmap quality`: wrench measures of point contacts read from JSON (docs/measures.md).
#include "quality_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "graspmap/error.hpp"
#include "graspmap/wrench.hpp"

namespace graspmap::cli {
namespace {

using nlohmann::ordered_json;

[[noreturn]] void fail(const std::string& source, const std::string& field, const std::string& what) {
  throw Error(source + ": " + field + ": " + what);
}

// Farther than this, lever arms and the torque scale lose their meaning (and overflow).
constexpr double kMaxCoordinate = 1e6;  // m

Eigen::Vector3d vec3(const ordered_json& j, const std::string& source, const std::string& field,
                     const char* requirement) {
  if (!j.is_array() || j.size() != 3) fail(source, field, requirement);
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) {
    const ordered_json& x = j[std::size_t(k)];
    if (!x.is_number()) fail(source, field, requirement);
    v(k) = x.get<double>();
    if (!std::isfinite(v(k))) fail(source, field, requirement);
  }
  return v;
}

void check_keys(const ordered_json& obj, const std::set<std::string>& allowed, const std::string& source,
                const std::string& prefix) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (!allowed.count(it.key())) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(source, prefix + it.key(), "unknown field (expected " + list + ")");
    }
  }
}

}  // namespace

std::string quality_report_json(const std::string& json_text, const std::string& source) {
  ordered_json root;
  try {
    root = ordered_json::parse(json_text);
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(source + ": invalid JSON: " + e.what());
  }
  if (!root.is_object()) throw Error(source + ": expected a JSON object with the field 'contacts'");
  check_keys(root, {"contacts", "friction", "cone_edges", "center", "torque_scale"}, source, "");

  if (!root.contains("contacts")) fail(source, "contacts", "missing (an array of contacts)");
  const ordered_json& jc = root["contacts"];
  if (!jc.is_array()) fail(source, "contacts", "must be an array of {\"position\", \"normal\"}");
  if (jc.empty()) fail(source, "contacts", "must hold at least 1 contact");
  std::vector<Contact> contacts;
  std::vector<int> finger;  // empty: each contact its own finger
  std::set<int> ended;      // fingers whose run of contacts has ended
  const bool by_finger = jc[0].is_object() && jc[0].contains("finger");
  for (std::size_t i = 0; i < jc.size(); ++i) {
    const std::string name = "contacts[" + std::to_string(i) + "]";
    const ordered_json& c = jc[i];
    if (!c.is_object()) fail(source, name, "must be an object {\"position\", \"normal\"}");
    check_keys(c, {"position", "normal", "finger"}, source, name + ".");
    if (!c.contains("position")) fail(source, name + ".position", "missing");
    if (!c.contains("normal")) fail(source, name + ".normal", "missing");
    Contact k;
    k.position = vec3(c["position"], source, name + ".position", "must be a finite 3-vector (m)");
    if (k.position.cwiseAbs().maxCoeff() > kMaxCoordinate)
      fail(source, name + ".position", "must lie within 1e6 m of the origin (is it in metres?)");
    k.normal = vec3(c["normal"], source, name + ".normal", "must be a non-zero finite 3-vector");
    const double len = k.normal.norm();
    if (!(len > 0) || !std::isfinite(len))
      fail(source, name + ".normal", "must be a non-zero finite 3-vector");
    k.normal /= len;
    contacts.push_back(k);
    if (c.contains("finger") != by_finger)
      fail(source, name + ".finger",
           by_finger ? "missing (contacts[0] has a finger: every contact needs one)"
                     : "given, but contacts[0] has none (all or none have a finger)");
    if (by_finger) {
      const ordered_json& f = c["finger"];
      if (!f.is_number_integer() || f.get<std::int64_t>() < 0 || f.get<std::int64_t>() > 1000000)
        fail(source, name + ".finger", "must be an integer in [0, 1000000], got " + f.dump());
      const int id = int(f.get<std::int64_t>());
      if (!finger.empty() && id != finger.back()) {
        ended.insert(finger.back());
        if (ended.count(id))
          fail(source, name + ".finger",
               "finger " + std::to_string(id) +
                   " again after another finger (a finger's contacts must be consecutive)");
      }
      finger.push_back(id);
    }
  }
  const std::size_t fingers = by_finger ? ended.size() + 1 : contacts.size();

  WrenchParams p;
  if (root.contains("friction")) {
    const ordered_json& f = root["friction"];
    if (!f.is_number()) fail(source, "friction", "must be a number >= 0");
    p.friction = f.get<double>();
    if (!std::isfinite(p.friction) || p.friction < 0)
      fail(source, "friction", "must be a finite number >= 0, got " + f.dump());
  }
  if (root.contains("cone_edges")) {
    const ordered_json& m = root["cone_edges"];
    bool ok = m.is_number_integer();
    if (!ok && m.is_number_float()) {
      const double d = m.get<double>();
      ok = std::isfinite(d) && d == std::floor(d) && std::abs(d) < 1e9;
    }
    if (!ok) fail(source, "cone_edges", "must be an integer in [3, 1024], got " + m.dump());
    const double d = m.get<double>();
    if (d < 3 || d > 1024) fail(source, "cone_edges", "must be an integer in [3, 1024], got " + m.dump());
    p.cone_edges = int(d);
  }
  bool default_center = true, default_scale = true;
  if (root.contains("center")) {
    p.center = vec3(root["center"], source, "center", "must be a finite 3-vector");
    default_center = false;
  } else {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& k : contacts) c += k.position;
    p.center = c / double(contacts.size());
  }
  if (root.contains("torque_scale")) {
    const ordered_json& t = root["torque_scale"];
    if (!t.is_number()) fail(source, "torque_scale", "must be a number > 0");
    p.torque_scale = t.get<double>();
    if (!std::isfinite(p.torque_scale) || !(p.torque_scale > 0))
      fail(source, "torque_scale", "must be a finite number > 0, got " + t.dump());
    default_scale = false;
  } else {
    double r = 0;
    for (const auto& k : contacts) r = std::max(r, (k.position - p.center).norm());
    p.torque_scale = r >= 1e-12 ? r : 1.0;
  }

  const WrenchMeasures w = wrench_measures(contacts, finger, p);
  auto num = [](double x) { return std::isfinite(x) ? ordered_json(x) : ordered_json(nullptr); };
  ordered_json out = ordered_json::object();
  out["contact_count"] = contacts.size();
  out["parameters"] = {
      {"friction", p.friction},
      {"cone_edges", p.cone_edges},
      {"center", {p.center.x(), p.center.y(), p.center.z()}},
      {"center_default", default_center},
      {"torque_scale", p.torque_scale},
      {"torque_scale_default", default_scale},
      {"fingers", fingers},
  };
  out["force_closure"] = w.force_closure;
  out["epsilon_l1"] = num(w.epsilon_l1);
  out["epsilon_linf"] = num(w.epsilon_linf);
  out["gws_volume_l1"] = num(w.gws_volume_l1);
  out["min_singular_value"] = num(w.min_singular_value);
  out["isotropy"] = num(w.isotropy);
  return out.dump(2) + "\n";
}

}  // namespace graspmap::cli
