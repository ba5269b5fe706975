// The design file (docs/design.md): grippers and sweeps, objects, map and metric settings. Every
// problem is found here, before any map is computed, and reported as one line naming the field.
#include <glob.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "graspmap/design.hpp"
#include "graspmap/error.hpp"
#include "graspmap/file_hash.hpp"
#include "graspmap/gripper_io.hpp"
#include "graspmap/input_file.hpp"
#include "graspmap/map_io.hpp"
#include "graspmap/object_input.hpp"
#include "graspmap/physics.hpp"
#include "graspmap/so3_grid.hpp"
#include "io/yaml_fields.hpp"

namespace graspmap {

namespace fs = std::filesystem;
using namespace yaml_fields;

namespace {

const std::vector<std::string_view> kTopKeys = {"grippers", "base", "sweep",   "combine",
                                                "objects",  "map",  "metrics", "physics"};
const std::vector<std::string_view> kObjectKeys = {"path", "support", "mass", "collision"};
/// physics: keys besides PhysicsParams' fields (sphere_radius left out: no sphere model here).
const std::vector<std::string_view> kPhysicsExtraKeys = {"trials", "seed", "table", "concavity",
                                                         "piece_depth"};
const std::vector<std::string_view> kMetricKeys = {
    "grade", "k", "top", "approach_bands", "approach_sectors", "orientation_neighbours"};
/// map: keys besides the parameter tables' fields.
const std::vector<std::string_view> kMapExtraKeys = {"method", "points", "mesh_spacing"};

std::string resolve(const std::string& folder, const std::string& path) {
  if (folder.empty() || fs::path(path).is_absolute()) return path;
  return (fs::path(folder) / path).string();
}

/// A gripper entry: a shipped name (no '/', no ".yaml") or a file relative to the design's folder.
std::string gripper_file(const Reporter& rep, const std::string& field, const YAML::Node& node,
                         const std::string& folder, const DesignLoadOptions& options) {
  if (!node.IsScalar() || node.Scalar().empty())
    rep.field(field, "expected a gripper file or shipped gripper name, got " + describe(node), node);
  const std::string& entry = node.Scalar();
  const std::string path = resolve(folder, entry);
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) return path;
  const bool bare = entry.find('/') == std::string::npos && fs::path(entry).extension() != ".yaml";
  if (bare && !options.gripper_dir.empty()) {
    const fs::path shipped = fs::path(options.gripper_dir) / (entry + ".yaml");
    if (fs::is_regular_file(shipped, ec)) return shipped.string();
  }
  rep.field(field,
            "'" + one_line(entry) + "' is neither a gripper file nor a shipped gripper" +
                (options.gripper_dir.empty() ? std::string(" (no shipped gripper folder)")
                                             : " (in " + options.gripper_dir + ")"),
            node);
}

GripperModel load_checked_gripper(const Reporter& rep, const std::string& field, const YAML::Node& at,
                                  const std::string& path) {
  try {
    return load_gripper(path);
  } catch (const Error& e) {
    rep.field(field, e.what(), at);
  }
}

/// One swept field: its key path in the gripper YAML and its values.
struct Sweep {
  std::string key;
  YAML::Node node;
  std::vector<double> values;
};

std::vector<Sweep> read_sweeps(const Reporter& rep, const Fields& top) {
  const YAML::Node& node = top.required("sweep");
  if (!node.IsMap() || node.size() == 0)
    rep.field("sweep", "expected a map of gripper field: [values], got " + describe(node), node);
  std::vector<Sweep> sweeps;
  std::set<std::string> seen;
  for (const auto& kv : node) {
    Sweep s{kv.first.IsScalar() ? kv.first.Scalar() : describe(kv.first), kv.second, {}};
    const std::string field = "sweep." + printable(s.key);
    if (!seen.insert(s.key).second) rep.fail("duplicate key '" + field + "'", kv.first);
    if (!s.node.IsSequence()) rep.field(field, "expected a list of values, got " + describe(s.node), s.node);
    if (s.node.size() == 0) rep.field(field, "empty sweep (expected a list of at least one value)", s.node);
    for (std::size_t i = 0; i < s.node.size(); ++i)
      s.values.push_back(top.to_number(field + "[" + std::to_string(i) + "]", s.node[i]));
    sweeps.push_back(std::move(s));
  }
  return sweeps;
}

/// The sweep's combinations: indices into each sweep's values, product (last key fastest) or zip.
std::vector<std::vector<std::size_t>> combinations(const Reporter& rep, const Fields& top,
                                                   const std::vector<Sweep>& sweeps) {
  const std::string mode = top.optional_string("combine").value_or("product");
  std::vector<std::vector<std::size_t>> out;
  if (mode == "zip") {
    for (const Sweep& s : sweeps)
      if (s.values.size() != sweeps.front().values.size())
        rep.field("combine",
                  "zip needs sweep lists of one length, got " + std::to_string(sweeps.front().values.size()) +
                      " values of '" + sweeps.front().key + "' and " + std::to_string(s.values.size()) +
                      " of '" + s.key + "'",
                  top.required("combine"));
    for (std::size_t i = 0; i < sweeps.front().values.size(); ++i) out.emplace_back(sweeps.size(), i);
    return out;
  }
  if (mode != "product")
    rep.field("combine", "expected 'product' or 'zip', got '" + one_line(mode) + "'",
              top.required("combine"));
  std::vector<std::size_t> index(sweeps.size(), 0);
  while (true) {
    out.push_back(index);
    std::size_t k = sweeps.size();
    while (k > 0 && ++index[k - 1] == sweeps[k - 1].values.size()) index[--k] = 0;
    if (k == 0) return out;
  }
}

/// Sets a dotted key path ("pad.width") of a gripper YAML tree.
void set_path(const Reporter& rep, const std::string& field, const YAML::Node& at, YAML::Node root,
              const std::string& key, double value) {
  YAML::Node node = root;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (part.empty() || !node.IsMap()) rep.field(field, "not a field path of the base gripper", at);
    if (dot == std::string::npos) {
      node[part] = format_number(value);
      return;
    }
    node.reset(node[part]);  // rebinds (operator= would assign the value)
    start = dot + 1;
  }
}

/// The gripper's error without its source and line (they name the generated text, not a file).
std::string gripper_problem(const std::string& message) {
  std::string m = message;
  if (m.rfind("@: ", 0) == 0) m = m.substr(3);
  const std::size_t line = m.rfind(" (line ");
  if (line != std::string::npos && m.back() == ')') m = m.substr(0, line);
  return m;
}

void read_base(const Reporter& rep, const Fields& top, const std::string& folder,
               const DesignLoadOptions& options, std::vector<DesignVariant>& designs) {
  const std::string path = gripper_file(rep, "base", top.required("base"), folder, options);
  const GripperModel base = load_checked_gripper(rep, "base", top.required("base"), path);
  if (!top.has("sweep")) {
    if (top.has("combine")) rep.field("combine", "needs a 'sweep'", top.required("combine"));
    designs.push_back({base.name, path, base, {}});
    return;
  }
  const std::vector<Sweep> sweeps = read_sweeps(rep, top);
  const YAML::Node tree = YAML::Load(base.yaml_text);
  for (const std::vector<std::size_t>& combo : combinations(rep, top, sweeps)) {
    YAML::Node copy = YAML::Clone(tree);
    DesignVariant v;
    v.name = base.name;
    v.source = path;
    for (std::size_t k = 0; k < sweeps.size(); ++k) {
      const double value = sweeps[k].values[combo[k]];
      const std::string field = "sweep." + sweeps[k].key + "[" + std::to_string(combo[k]) + "]";
      set_path(rep, field, sweeps[k].node[combo[k]], copy, sweeps[k].key, value);
      v.swept[sweeps[k].key] = value;
      v.name += " " + sweeps[k].key + "=" + format_number(value);
    }
    copy["name"] = v.name;
    YAML::Emitter out;
    out << copy;
    try {
      v.gripper = parse_gripper(out.c_str(), "@");
    } catch (const Error& e) {
      // Name the swept value the gripper's message names, else the whole combination.
      const std::string problem = gripper_problem(e.what());
      for (std::size_t k = 0; k < sweeps.size(); ++k)
        if (problem.find("field '" + sweeps[k].key + "'") != std::string::npos)
          rep.field("sweep." + sweeps[k].key + "[" + std::to_string(combo[k]) + "]",
                    format_number(sweeps[k].values[combo[k]]) + " makes an invalid gripper: " + problem,
                    sweeps[k].node[combo[k]]);
      rep.field("sweep", "'" + v.name + "' is an invalid gripper: " + problem, top.required("sweep"));
    }
    designs.push_back(std::move(v));
  }
}

std::vector<DesignVariant> read_designs(const Reporter& rep, const Fields& top, const std::string& folder,
                                        const DesignLoadOptions& options) {
  std::vector<DesignVariant> designs;
  if (top.has("sweep") && !top.has("base"))
    rep.field("sweep", "needs a 'base' gripper", top.required("sweep"));
  if (!top.has("grippers") && !top.has("base"))
    rep.fail("missing 'grippers' (a list of gripper files or names) or 'base' (a gripper to sweep)",
             top.node());
  if (top.has("grippers")) {
    const YAML::Node& list = top.required("grippers");
    if (!list.IsSequence())
      rep.field("grippers", "expected a list of gripper files or names, got " + describe(list), list);
    if (list.size() == 0) rep.field("grippers", "empty list (expected at least one gripper)", list);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string field = "grippers[" + std::to_string(i) + "]";
      const std::string path = gripper_file(rep, field, list[i], folder, options);
      GripperModel g = load_checked_gripper(rep, field, list[i], path);
      designs.push_back({g.name, path, g, {}});
    }
  }
  if (top.has("base")) read_base(rep, top, folder, options, designs);
  std::set<std::string> names;
  for (const DesignVariant& d : designs)
    if (!names.insert(d.name).second)
      rep.fail("two designs are named '" + d.name + "' (each gripper must have its own name)", top.node());
  return designs;
}

std::vector<std::string> expand(const Reporter& rep, const std::string& field, const YAML::Node& at,
                                const std::string& folder, const std::string& pattern) {
  const std::string full = resolve(folder, pattern);
  if (full.find_first_of("*?[") == std::string::npos) {
    std::error_code ec;
    if (!fs::exists(full, ec)) rep.field(field, "no such file '" + one_line(full) + "'", at);
    if (!fs::is_regular_file(full, ec))
      rep.field(field, "'" + one_line(full) + "' is not a regular file", at);
    return {full};
  }
  glob_t g{};
  const int rc = ::glob(full.c_str(), 0, nullptr, &g);
  std::vector<std::string> out;
  for (std::size_t i = 0; rc == 0 && i < g.gl_pathc; ++i) {
    std::error_code ec;
    if (fs::is_regular_file(g.gl_pathv[i], ec)) out.emplace_back(g.gl_pathv[i]);
  }
  globfree(&g);
  if (out.empty()) rep.field(field, "no file matches '" + one_line(full) + "'", at);
  return out;  // sorted by glob
}

std::vector<DesignObject> read_objects(const Reporter& rep, const Fields& top, const std::string& folder) {
  const YAML::Node& list = top.required("objects");
  if (!list.IsSequence())
    rep.field("objects", "expected a list of object files or globs, got " + describe(list), list);
  if (list.size() == 0) rep.field("objects", "no objects (expected at least one file or glob)", list);
  std::vector<DesignObject> objects;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string field = "objects[" + std::to_string(i) + "]";
    DesignObject base;
    std::string pattern;
    std::optional<Fields> f;
    if (list[i].IsMap()) {
      f.emplace(rep, list[i], field, kObjectKeys, std::vector<std::string_view>{}, std::string_view{}, true);
      pattern = f->string("path");
      if (const auto support = f->optional_string("support")) {
        try {
          parse_support(*support, base.support, "support");
        } catch (const Error& e) {
          rep.field(field + ".support", std::string(e.what()).substr(9), f->required("support"));
        }
      }
      if (const auto mass = f->optional_number("mass")) {
        if (!(*mass > 0))
          rep.field(field + ".mass", "must be > 0 (kg), got " + format_number(*mass), f->required("mass"));
        base.mass = mass;
      }
      if (const auto collision = f->optional_string("collision")) {
        base.collision = *collision;
        if (*collision != "pieces" && *collision != "convex-hull") {
          base.collision = resolve(folder, *collision);
          std::error_code ec;
          if (!fs::is_directory(base.collision, ec))
            rep.field(field + ".collision",
                      "expected 'pieces', 'convex-hull' or a folder of convex hull meshes, got '" +
                          one_line(*collision) + "' (no such folder)",
                      f->required("collision"));
        }
      }
    } else if (list[i].IsScalar()) {
      pattern = list[i].Scalar();
    } else {
      rep.field(field, "expected a file, a glob or a map with 'path', got " + describe(list[i]), list[i]);
    }
    const std::string path_field = f ? field + ".path" : field;
    const YAML::Node at = f ? f->required("path") : list[i];  // a copy shares the node (no assignment)
    for (const std::string& path : expand(rep, path_field, at, folder, pattern)) {
      DesignObject o = base;
      o.path = path;
      o.name = folder.empty() ? path : fs::path(path).lexically_relative(folder).string();
      if (!seen.insert(fs::weakly_canonical(path).string()).second)
        rep.field(path_field, "'" + o.name + "' is listed twice", at);
      try {
        o.file_hash = file_fnv1a64(path);
      } catch (const Error& e) {
        rep.field(path_field, e.what(), at);
      }
      objects.push_back(std::move(o));
    }
  }
  return objects;
}

/// Sets `key` from the field table when it names one of its fields; false otherwise.
template <class Params>
bool set_table_field(const Reporter& rep, const Fields& f, const std::vector<ParamField<Params>>& table,
                     const std::string& key, Params& params) {
  for (const ParamField<Params>& field : table) {
    if (key != field.name) continue;
    const YAML::Node& node = f.required(key);
    const std::string path = f.join(key);
    std::optional<double> v;
    if (node.IsScalar()) v = scalar_to_double(node.Scalar());
    if (!v) rep.field(path, "expected a number, got " + describe(node), node);
    if (!field.accepts(*v))
      rep.field(path, "must be " + field.range_text() + ", got " + format_number(*v), node);
    std::visit(
        [&](auto member) {
          using T = std::remove_reference_t<decltype(params.*member)>;
          if constexpr (std::is_same_v<T, int>) {
            if (*v != std::floor(*v)) rep.field(path, "expected an integer, got " + format_number(*v), node);
          }
          params.*member = T(*v);
        },
        field.member);
    return true;
  }
  return false;
}

void read_map_settings(const Reporter& rep, const Fields& top, DesignStudy& study) {
  if (!top.has("map")) return;
  std::vector<std::string> names;
  const auto add = [&](const auto& table) {
    for (const auto& field : table) names.emplace_back(field.name);
  };
  add(map_param_fields());
  add(simulation_param_fields());
  add(measure_param_fields());
  add(surface_scan_param_fields());
  add(acceptance_param_fields());
  for (const std::string_view k : kMapExtraKeys) names.emplace_back(k);
  const std::vector<std::string_view> allowed(names.begin(), names.end());
  const Fields f(rep, top.required("map"), "map", allowed);
  MapParams& p = study.map;
  for (const auto& [key, node] : f.entries()) {
    if (set_table_field(rep, f, map_param_fields(), key, p) ||
        set_table_field(rep, f, simulation_param_fields(), key, p.simulation) ||
        set_table_field(rep, f, measure_param_fields(), key, p.measures) ||
        set_table_field(rep, f, surface_scan_param_fields(), key, p.surface) ||
        set_table_field(rep, f, acceptance_param_fields(), key, p.acceptance))
      continue;
    if (key == "method") {
      const auto method = parse_scan_method(f.string("method"));
      if (!method) rep.field("map.method", "expected 'surface' or 'volume', got " + describe(node), node);
      p.method = *method;
    } else if (key == "points") {
      const double n = f.number("points");
      if (n != std::floor(n) || n < 1 || n > 1e8)
        rep.field("map.points", "expected an integer within [1, 100000000], got " + format_number(n), node);
      study.sampling.point_count = int(n);
    } else if (key == "mesh_spacing") {
      const double s = f.number("mesh_spacing");
      if (s < 0) rep.field("map.mesh_spacing", "must be >= 0, got " + format_number(s), node);
      study.sampling.spacing = s;
    }
  }
  if (f.has("orientations") && !is_valid_orientation_count(p.orientations))
    rep.field("map.orientations", "must be a grid size: " + valid_orientation_counts(),
              f.required("orientations"));
  try {
    check(p);
  } catch (const Error& e) {
    rep.field("map", e.what(), top.required("map"));
  }
}

void read_metric_settings(const Reporter& rep, const Fields& top, DesignMetricParams& m) {
  if (!top.has("metrics")) return;
  const Fields f(rep, top.required("metrics"), "metrics", kMetricKeys, {}, {}, true);
  if (const auto g = f.optional_number("grade")) m.grade = *g;
  const auto integer = [&](const char* key, int& out) {
    const auto v = f.optional_number(key);
    if (!v) return;
    if (*v != std::floor(*v) || std::abs(*v) > 1e9)
      rep.field(f.join(key), "expected an integer, got " + format_number(*v), f.required(key));
    out = int(*v);
  };
  integer("k", m.k);
  integer("top", m.top);
  integer("approach_bands", m.approach_bands);
  integer("approach_sectors", m.approach_sectors);
  integer("orientation_neighbours", m.orientation_neighbours);
  try {
    check(m);
  } catch (const Error& e) {
    const std::string msg = e.what();  // "DesignMetricParams::k: must be ..."
    const std::size_t colon = msg.find(": ");
    const std::string key = msg.substr(20, colon - 20);
    rep.field("metrics." + key, msg.substr(colon + 2), f.has(key) ? f.required(key) : f.node());
  }
}

void read_physics_settings(const Reporter& rep, const Fields& top, DesignPhysicsParams& p) {
  if (!top.has("physics")) return;
  std::vector<std::string_view> allowed(kPhysicsExtraKeys);
  for (const auto& field : physics_param_fields())
    if (std::string_view(field.name) != "sphere_radius") allowed.emplace_back(field.name);
  const Fields f(rep, top.required("physics"), "physics", allowed, {}, {}, true);
  if (!f.has("trials")) rep.fail("missing required field 'physics.trials' (cells tried per map)", f.node());
  const auto integer = [&](const char* key, double max) {
    const double v = f.number(key);
    if (v != std::floor(v) || v < 0 || v > max)
      rep.field(f.join(key),
                "expected an integer within [0, " + format_number(max) + "], got " + format_number(v),
                f.required(key));
    return v;
  };
  p.trials = int(integer("trials", 1e6));
  if (p.trials < 1)
    rep.field("physics.trials", "must be >= 1 (leave out 'physics' for none), got 0", f.required("trials"));
  if (f.has("seed")) p.seed = std::uint64_t(integer("seed", 9007199254740992.0));
  if (f.has("table")) {
    const YAML::Node& node = f.required("table");
    const std::string v = node.IsScalar() ? node.Scalar() : std::string();
    if (v != "true" && v != "false")
      rep.field("physics.table", "expected true or false, got " + describe(node), node);
    p.table = v == "true";
  }
  for (const char* key : {"concavity", "piece_depth"}) {
    if (!f.has(key)) continue;
    const double v = f.number(key);
    if (!(v > 0) || v > 1)
      rep.field(f.join(key), "must be within (0, 1] m, got " + format_number(v), f.required(key));
    (std::string_view(key) == "concavity" ? p.concavity : p.piece_depth) = v;
  }
  for (const auto& [key, node] : f.entries()) set_table_field(rep, f, physics_param_fields(), key, p.physics);
  p.friction_given = f.has("friction");
  p.mass_given = f.has("object_mass");
  try {
    check(p.physics);
  } catch (const Error& e) {
    const std::string msg = e.what();  // "PhysicsParams::timestep: must be ..."
    const std::size_t colon = msg.find(": ");
    const std::string key = msg.rfind("PhysicsParams::", 0) == 0 ? msg.substr(15, colon - 15) : std::string();
    rep.field("physics" + (key.empty() ? std::string() : "." + key), msg.substr(colon + 2),
              !key.empty() && f.has(key) ? f.required(key) : f.node());
  }
}

}  // namespace

DesignStudy parse_design(const std::string& yaml_text, const std::string& source, const std::string& folder,
                         const DesignLoadOptions& options) {
  const Reporter rep(source, "design fields");
  const YAML::Node root = load_yaml(yaml_text, rep);
  if (!root.IsDefined() || root.IsNull()) rep.fail("empty design file (expected grippers and objects)");
  const Fields top(rep, root, "", kTopKeys, {}, {}, true);
  DesignStudy study;
  study.source = source;
  read_map_settings(rep, top, study);
  read_metric_settings(rep, top, study.metrics);
  read_physics_settings(rep, top, study.physics);
  study.designs = read_designs(rep, top, folder, options);
  if (!top.has("objects")) rep.fail("missing required field 'objects' (the object files)", root);
  study.objects = read_objects(rep, top, folder);
  return study;
}

DesignStudy load_design(const std::string& path, const DesignLoadOptions& options) {
  const std::string text = read_input_file(path);
  return parse_design(text, path, fs::path(path).parent_path().string(), options);
}

}  // namespace graspmap
