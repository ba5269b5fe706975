// The field tables of the map's parameters (include/graspmap/parameters.hpp): every field is
// checked against its range (NaN never passes), errors name "Struct::field", the defaults pass,
// and a map stores every field under its name.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "analytic_shapes.hpp"
#include "graspmap/map_builder.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

using test::kInf;
using test::kNaN;

// Sets field `f` of the struct that `part` selects in `p` to `v` (rounded for an int field).
template <class Params>
void set_field(Params& p, const ParamField<Params>& f, double v) {
  std::visit(
      [&](auto member) {
        using T = std::remove_reference_t<decltype(p.*member)>;
        if constexpr (std::is_same_v<T, int>)
          p.*member = std::isfinite(v) && std::abs(v) < 2e9 ? int(v) : -1;  // ints cannot hold NaN
        else
          p.*member = v;
      },
      f.member);
}

// Every field of `table` (a part of MapParams that `part` selects) must refuse NaN, values just
// outside its range and inf unless it allows inf, with a message naming `group::field`, and accept
// its default and the ends of its range.
template <class Params, class Part>
void check_table(const std::vector<ParamField<Params>>& table, const char* group, Part part) {
  ASSERT_FALSE(table.empty()) << group;
  for (const ParamField<Params>& f : table) {
    SCOPED_TRACE(std::string(group) + "::" + f.name);
    const std::string name = std::string(group) + "::" + f.name;
    const MapParams defaults;
    EXPECT_NO_THROW(check(defaults));
    EXPECT_TRUE(f.accepts(f.get(part(const_cast<MapParams&>(defaults)))));
    auto refuses = [&](double v) {
      MapParams p;
      set_field(part(p), f, v);
      const std::string expected = name + ": must be " + f.range_text();
      EXPECT_GRASPMAP_ERROR(check(p), expected.c_str());
    };
    auto accepts = [&](double v) {
      MapParams p;
      set_field(part(p), f, v);
      if (f.name == std::string("cone_edges") && v < 3) return;  // a rule the table cannot state
      EXPECT_NO_THROW(check(p)) << v;
    };
    if (std::holds_alternative<double Params::*>(f.member)) {
      refuses(kNaN);
      refuses(-kInf);
      if (f.infinite)
        accepts(kInf);
      else
        refuses(kInf);
    }
    const double low = f.range == ParamRange::Symmetric ? -f.max : 0.0;
    if (f.range == ParamRange::Positive)
      refuses(0.0);
    else
      accepts(low);
    refuses(low - 1.0);
    if (f.max < std::numeric_limits<double>::max()) {
      accepts(f.max);
      refuses(f.max * 2 + 1);
    }
  }
}

TEST(MapParams, EveryFieldIsCheckedAgainstItsTable) {
  check_table(map_param_fields(), "MapParams", [](MapParams& p) -> MapParams& { return p; });
  check_table(simulation_param_fields(), "SimulationParams",
              [](MapParams& p) -> SimulationParams& { return p.simulation; });
  check_table(measure_param_fields(), "MeasureParams",
              [](MapParams& p) -> MeasureParams& { return p.measures; });
  check_table(surface_scan_param_fields(), "SurfaceScanParams",
              [](MapParams& p) -> SurfaceScanParams& { return p.surface; });
  check_table(acceptance_param_fields(), "AcceptanceParams",
              [](MapParams& p) -> AcceptanceParams& { return p.acceptance; });
}

TEST(MapParams, ConeEdgesBelowThreeAreRefused) {
  MapParams p;
  p.measures.cone_edges = 2;
  EXPECT_GRASPMAP_ERROR(check(p), "MeasureParams::cone_edges: must be >= 3, got 2");
}

TEST(MapParams, RangeTextSaysWhatPasses) {
  const auto& sim = simulation_param_fields();
  EXPECT_EQ(sim.at(0).range_text(), "within [-0.05, 0.05]");  // collision_margin
  for (const auto& f : acceptance_param_fields())
    if (f.name == std::string("max_friction_load")) {
      EXPECT_EQ(f.range_text(), "> 0, or inf");
    }
  for (const auto& f : map_param_fields())
    if (f.name == std::string("resolution")) {
      EXPECT_EQ(f.range_text(), "within (0, 1]");
    }
}

TEST(MapParams, StoredParametersNameEveryField) {
  MapParams p;
  p.measures.friction = 0.7;
  p.acceptance.max_push = kInf;
  p.acceptance.friction_cone = false;
  const std::map<std::string, double> stored = stored_parameters(p);
  std::set<std::string> names;
  auto add = [&](const auto& table) {
    for (const auto& f : table) EXPECT_TRUE(names.insert(f.name).second) << f.name << " appears twice";
  };
  add(map_param_fields());
  add(simulation_param_fields());
  add(measure_param_fields());
  add(surface_scan_param_fields());
  add(acceptance_param_fields());
  for (const std::string& n : names) EXPECT_EQ(stored.count(n), 1u) << n;
  EXPECT_EQ(stored.size(), names.size() + 1);  // + require_friction_cone
  EXPECT_EQ(stored.at("friction"), 0.7);
  EXPECT_EQ(stored.at("max_push"), kInf);
  EXPECT_EQ(stored.at("require_friction_cone"), 0.0);
  EXPECT_EQ(stored.at("orientations"), 88.0);
}

TEST(MapParams, BuiltMapStoresResolvedValues) {
  const ObjectModel object(test::box_cloud({0.04, 0.06, 0.08}, 0.005));
  GripperModel gripper = test::parallel_gripper();
  gripper.force = 42.0;
  MapParams p;
  p.resolution = 0.01;
  p.orientations = 72;
  p.measures.object_mass = 0.3;
  const GraspMap map = build_map(object, gripper, p);
  EXPECT_EQ(map.parameters.at("grip_force"), 42.0);  // 0 = the gripper's force
  EXPECT_EQ(map.parameters.at("object_mass"), 0.3);
  EXPECT_EQ(map.parameters.at("resolution"), map.grid.resolution);
  EXPECT_EQ(map.parameters.at("orientations"), 72.0);
  EXPECT_EQ(map.parameters.at("margin_factor"), p.surface.margin_factor);
  EXPECT_EQ(map.parameters.count("contact_band"), 1u);
  EXPECT_EQ(map.parameters.count("acceptance_applied"), 1u);
}

}  // namespace
}  // namespace graspmap
