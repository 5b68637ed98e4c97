#include "localization_params.h"

#include <set>
#include <sstream>

namespace minor {

// The localizer's motion model, matcher, temperatures and travel gate default to
// mapping's defaults, as loadLocalizationParams derives them from mapping's values.
LocalizationParams::LocalizationParams() {
  const int particles = localizer.particles;
  localizer = localizerOptions(NodeParams().slam);
  localizer.particles = particles;
}

std::vector<std::string> loadLocalizationParams(const ParamSource& source, NodeParams* node,
                                                LocalizationParams* p) {
  std::vector<std::string> errors = loadParams(source, node);
  // The motion model, matcher and temperatures are mapping's; then this table.
  const LocalizerOptions from_slam = localizerOptions(node->slam);
  // Unless set here, the travel gate is mapping's too.
  const int particles = p->localizer.particles;
  p->localizer = from_slam;
  p->localizer.particles = particles;
  visitLocalizationParams(
      *p, [&](const char* name, auto& field, const char* unit, const Limits& limits, const char*) {
        readDeclaredParam(source, name, field, unit, limits, &errors);
      });
  if (p->map.empty())
    errors.push_back("map: no map given (the map's YAML file, e.g. map:=/path/map.yaml)");
  const int set = (p->initial_pose_x == p->initial_pose_x) +
                  (p->initial_pose_y == p->initial_pose_y) +
                  (p->initial_pose_a == p->initial_pose_a);
  if (set != 0 && set != 3)
    errors.push_back("initial_pose_x, initial_pose_y, initial_pose_a: give all three or none");
  return errors;
}

std::vector<std::string> unknownLocalizationParams(const ParamSource& source) {
  std::set<std::string> known;
  LocalizationParams probe;
  visitLocalizationParams(probe, [&](const char* n, auto&, const char*, const Limits&,
                                     const char*) { known.insert(n); });
  std::vector<std::string> unknown;
  for (const std::string& n : unknownParams(source))
    if (!known.count(n))
      unknown.push_back(n);
  return unknown;
}

std::string formatLocalizationParamsMarkdown() {
  std::ostringstream out;
  LocalizationParams p;
  visitLocalizationParams(
      p, [&](const char* name, auto& field, const char* unit, const Limits& limits,
             const char* meaning) { out << paramMarkdownRow(name, field, unit, limits, meaning); });
  return out.str();
}

}  // namespace minor
