// localization_node's parameters (loadLocalizationParams): read against their
// declared types and limits exactly as mapping's are, every declared name read,
// the start pose all or nothing, and the table the docs show.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "amcl_names.h"
#include "localization_params.h"
#include "param_source.h"

using namespace minor;

namespace {

using Errors = std::vector<std::string>;

std::vector<std::string> load(const MapParamSource& src, LocalizationParams* p) {
  NodeParams node;
  return loadLocalizationParams(src, &node, p);
}

}  // namespace

TEST(LocalizationParams, DefaultsNeedOnlyAMap) {
  MapParamSource src;
  src.set("map", "/maps/house.yaml");
  LocalizationParams p;
  ASSERT_EQ(load(src, &p), Errors());
  EXPECT_EQ(p.map, "/maps/house.yaml");
  EXPECT_FALSE(p.hasInitialPose());  // unset: a global search
  // The travel gate is mapping's unless set here.
  EXPECT_DOUBLE_EQ(p.localizer.minimum_travel_distance, NodeParams().slam.minimum_travel_distance);
  EXPECT_EQ(p.localizer.particles, LocalizerOptions().particles);
}

// An empty string set where a value is needed is one clear error, as mapping's
// map_frame: '' is; for the map, the same as giving none.
TEST(LocalizationParams, AnEmptyMapIsOneClearError) {
  const std::string none = "map: no map given (the map's YAML file, e.g. map:=/path/map.yaml)";
  MapParamSource src;
  src.set("map", "");  // <param name="map" value=""/>
  LocalizationParams p;
  EXPECT_EQ(load(src, &p), Errors{none});
  MapParamSource unset;
  LocalizationParams q;
  EXPECT_EQ(load(unset, &q), Errors{none});
  // Mapping's strings in the same namespace are checked as mapping checks them.
  MapParamSource frame;
  frame.set("map", "m.yaml");
  frame.set("base_frame", "");
  LocalizationParams r;
  EXPECT_EQ(load(frame, &r), Errors{"base_frame: must not be empty"});
}

TEST(LocalizationParams, OutOfRangeAndMistypedValuesNameTheParameter) {
  const std::pair<const char*, const char*> cases[] = {
      {"localization_particles", "0"}, {"localization_particles", "99999999999"},
      {"seed_sigma_theta", "4"},       {"global_min_fit", "1.5"},
      {"max_correction_xy", "0"},      {"lost_after", "-1"},
      {"initial_pose_x", "1e9"},       {"update_min_d", "-0.1"},
  };
  for (const auto& c : cases) {
    MapParamSource src;
    src.set("map", "m.yaml");
    src.set(c.first, c.second);
    LocalizationParams p;
    const std::vector<std::string> errors = load(src, &p);
    ASSERT_EQ(errors.size(), 1u) << c.first << " = " << c.second;
    EXPECT_EQ(errors[0].rfind(std::string(c.first) + ": ", 0), 0u) << errors[0];
    EXPECT_NE(errors[0].find("outside"), std::string::npos) << errors[0];
  }
  MapParamSource src;
  src.set("map", "m.yaml");
  src.set("localization_particles", "0");
  src.set("use_minorgrid", "maybe");
  LocalizationParams p;
  // In the table's order.
  EXPECT_EQ(load(src, &p), (Errors{"use_minorgrid: 'maybe' (the command line) is not true or "
                                   "false",
                                   "localization_particles: 0 is outside [1, 1000]"}));
  EXPECT_EQ(p.localizer.particles, LocalizerOptions().particles);  // the bad value is not taken
}

TEST(LocalizationParams, StartPoseIsAllOrNothingAndNanMeansUnset) {
  MapParamSource src;
  src.set("map", "m.yaml");
  src.set("initial_pose_x", "1.5");
  LocalizationParams p;
  EXPECT_EQ(load(src, &p),
            Errors{"initial_pose_x, initial_pose_y, initial_pose_a: give all three or none"});
  src.set("initial_pose_y", "-2");
  src.set("initial_pose_a", "0.5");
  LocalizationParams q;
  ASSERT_EQ(load(src, &q), Errors());
  EXPECT_TRUE(q.hasInitialPose());
  EXPECT_DOUBLE_EQ(q.initial_pose_y, -2.0);
  // .nan is what "unset" is: accepted for the start pose only (its default).
  MapParamSource nan;
  nan.set("map", "m.yaml");
  nan.set("initial_pose_x", ".nan");
  nan.set("initial_pose_y", ".nan");
  nan.set("initial_pose_a", ".nan");
  nan.set("seed_sigma_xy", ".nan");
  LocalizationParams r;
  EXPECT_EQ(load(nan, &r), Errors{"seed_sigma_xy: nan m is outside [0, 10]"});
  EXPECT_FALSE(r.hasInitialPose());
}

// Every declared parameter is read: each set to a value other than its default
// (within its limits) comes back in its field, and none is taken for unknown.
TEST(LocalizationParams, EveryDeclaredParameterIsRead) {
  MapParamSource src;
  std::vector<std::string> names;
  LocalizationParams wanted;
  visitLocalizationParams(
      wanted, [&](const char* name, auto& field, const char*, const Limits& limits, const char*) {
        using T = std::decay_t<decltype(field)>;
        names.push_back(name);
        if constexpr (std::is_same_v<T, std::string>) {
          field = "/maps/other.yaml";
          src.set(name, field);
        } else if constexpr (std::is_same_v<T, bool>) {
          field = !field;
          src.set(name, field ? "true" : "false");
        } else {
          // The upper limit, or the lower one where the default already is the upper.
          double v = static_cast<double>(field) == limits.max ? limits.min : limits.max;
          if (std::is_same_v<T, int>)
            v = std::floor(v);
          field = static_cast<T>(v);
          src.set(name, paramValueText(field));
        }
      });
  ASSERT_GT(names.size(), 20u);
  EXPECT_EQ(unknownLocalizationParams(src), Errors());
  LocalizationParams p;
  ASSERT_EQ(load(src, &p), Errors());
  std::vector<std::string> got, want;
  visitLocalizationParams(p, [&](const char* n, auto& f, const char*, const Limits&, const char*) {
    got.push_back(std::string(n) + ": " + paramValueText(f));
  });
  visitLocalizationParams(wanted,
                          [&](const char* n, auto& f, const char*, const Limits&, const char*) {
                            want.push_back(std::string(n) + ": " + paramValueText(f));
                          });
  EXPECT_EQ(got, want);
}

TEST(LocalizationParams, UnknownNamesSkipMappingsAndOurs) {
  MapParamSource src;
  src.set("map", "m.yaml");
  src.set("particles", "4");         // mapping's
  src.set("global_min_fit", "0.5");  // ours
  src.set("laser_z_hit", "0.9");     // amcl's
  EXPECT_EQ(unknownLocalizationParams(src), (std::vector<std::string>{"laser_z_hit"}));
}

// The docs' table: one row per parameter, the defaults as loading gives them.
TEST(LocalizationParams, MarkdownRowsCarryTheDefaults) {
  const std::string md = formatLocalizationParamsMarkdown();
  size_t rows = 0;
  LocalizationParams p;
  visitLocalizationParams(
      p, [&](const char*, auto&, const char*, const Limits&, const char*) { ++rows; });
  EXPECT_EQ(static_cast<size_t>(std::count(md.begin(), md.end(), '\n')), rows);
  EXPECT_NE(md.find("| `~initial_pose_x` | double | `unset` | m | [-1000000, 1000000] or unset |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| `~map` | string | `\"\"` | - | not empty |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `~update_min_d` | double | `" +
                    paramValueText(NodeParams().slam.minimum_travel_distance) + "` | m |"),
            std::string::npos)
      << md;
}

// The amcl -> minor table behind the unknown-parameter hints: every amcl name
// once, every minor name it gives one the node reads (its own or mapping's).
TEST(LocalizationParams, EveryAmclEquivalentIsAParameterTheNodeReads) {
  std::set<std::string> names, listed;
  LocalizationParams p;
  visitLocalizationParams(
      p, [&](const char* n, auto&, const char*, const Limits&, const char*) { names.insert(n); });
  NodeParams node;
  visitParams(node, [&](const char* n, auto&, const char*, const Limits&, const char*) {
    names.insert(n);
  });
  for (const AmclName& a : amclNames()) {
    EXPECT_TRUE(listed.insert(a.amcl).second) << a.amcl << " is listed twice";
    EXPECT_STRNE(a.note, "") << a.amcl;
    if (*a.minor) {
      EXPECT_TRUE(names.count(a.minor)) << a.amcl << " -> " << a.minor << " is not a parameter";
    }
  }
  EXPECT_NE(amclHint("kld_err").find("no equivalent"), std::string::npos);
  EXPECT_EQ(amclHint("update_min_d"), "");  // the same name: known, no hint
}
