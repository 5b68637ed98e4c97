#include "localization_params.h"

#include <cstdio>
#include <set>
#include <sstream>
#include <type_traits>

namespace minor {

LocalizationParams::LocalizationParams() = default;

namespace {

std::string text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}
std::string text(long long v) {
  return std::to_string(v);
}
std::string text(const std::string& v) {
  return v.empty() ? "\"\"" : v;
}

}  // namespace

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
        using T = std::decay_t<decltype(field)>;
        using Read = std::conditional_t<std::is_same_v<T, int>, long long, T>;
        Read value = field;
        const std::string err = source.read(name, &value);
        if (!err.empty()) {
          errors.push_back(err);
          return;
        }
        if constexpr (!std::is_same_v<T, std::string> && !std::is_same_v<T, bool>) {
          if (value == value && !limits.admits(static_cast<double>(value))) {
            errors.push_back(std::string(name) + ": " + text(value) + (*unit ? " " : "") + unit +
                             " is outside " + limits.text());
            return;
          }
        }
        field = static_cast<T>(value);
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
  out << "| name | type | default | unit | meaning |\n|---|---|---|---|---|\n";
  LocalizationParams p;
  visitLocalizationParams(
      p, [&](const char* name, auto& field, const char* unit, const Limits&, const char* meaning) {
        using T = std::decay_t<decltype(field)>;
        const char* type = std::is_same_v<T, std::string> ? "string"
                           : std::is_same_v<T, bool>      ? "bool"
                           : std::is_same_v<T, int>       ? "int"
                                                          : "double";
        std::string value;
        if constexpr (std::is_same_v<T, int>)
          value = text(static_cast<long long>(field));
        else if constexpr (std::is_same_v<T, bool>)
          value = field ? "true" : "false";
        else
          value = text(field);
        out << "| `" << name << "` | " << type << " | " << (value == "nan" ? "unset" : value)
            << " | " << unit << " | " << meaning << " |\n";
      });
  return out.str();
}

}  // namespace minor
