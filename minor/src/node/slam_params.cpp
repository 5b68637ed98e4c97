#include "slam_params.h"

#include <algorithm>
#include <cstdio>
#include <set>
#include <sstream>
#include <type_traits>

namespace minor {

NodeParams::NodeParams() {
  // Node defaults that differ from the core's bare defaults.
  slam.scan.match_point_spacing = 0.05;
  slam.scan.no_return_clear_range = 2.0;
}

namespace {

// Ten significant digits: enough to give back every default exactly enough
// (20 degrees in radians is 0.3490658504), short for the round ones.
std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
}

template <typename T>
std::string valueText(const T& v) {
  if constexpr (std::is_same_v<T, bool>)
    return v ? "true" : "false";
  else if constexpr (std::is_same_v<T, std::string>)
    return v.empty() ? "\"\"" : v;  // an empty YAML value would read as null
  else if constexpr (std::is_integral_v<T>)
    return std::to_string(v);
  else
    return number(static_cast<double>(v));
}

template <typename T>
const char* typeName() {
  return std::is_same_v<T, bool>          ? "bool"
         : std::is_same_v<T, int>         ? "int"
         : std::is_same_v<T, std::string> ? "string"
                                          : "double";
}

}  // namespace

std::string Limits::text() const {
  return std::string(min_open ? "(" : "[") + number(min) + ", " + number(max) +
         (max_open ? ")" : "]");
}

std::vector<std::string> loadParams(const ParamSource& source, NodeParams* p) {
  std::vector<std::string> errors;
  visitParams(
      *p, [&](const char* name, auto& field, const char* unit, const Limits& limits, const char*) {
        using T = std::decay_t<decltype(field)>;
        // Integers are read wide, so that a huge one is reported against its limits.
        using Read = std::conditional_t<std::is_same_v<T, int>, long long, T>;
        Read value = field;
        const std::string err = source.read(name, &value);
        if (!err.empty()) {
          errors.push_back(err);
          return;
        }
        if constexpr (std::is_same_v<T, std::string>) {
          if (value.empty() && !limits.empty_ok) {
            errors.push_back(std::string(name) + ": must not be empty");
            return;
          }
        } else if constexpr (!std::is_same_v<T, bool>) {
          if (!limits.admits(static_cast<double>(value))) {
            errors.push_back(std::string(name) + ": " + valueText(value) + (*unit ? " " : "") +
                             unit + " is outside " + limits.text());
            return;
          }
        }
        field = static_cast<T>(value);
      });
  p->slam.seed = static_cast<uint64_t>(p->seed);
  // Closure edges weigh their matches as the filter weighs its own.
  p->slam.loop.match_temperature = p->slam.match_temperature;
  return errors;
}

std::vector<std::string> unknownParams(const ParamSource& source) {
  std::set<std::string> known;
  NodeParams probe;
  visitParams(probe, [&](const char* n, auto&, const char*, const Limits&, const char*) {
    known.insert(n);
  });
  std::vector<std::string> unknown;
  for (const std::string& n : source.names())
    if (!known.count(n))
      unknown.push_back(n);
  return unknown;
}

RenderOptions renderOptions(const NodeParams& params) {
  RenderOptions r;
  r.occupied_threshold = params.occupied_threshold;
  r.peak_fraction = params.occupied_peak_fraction;
  r.peak_radius = params.occupied_peak_radius;
  return r;
}

std::string formatParams(NodeParams params) {
  std::ostringstream out;
  visitParams(params, [&](const char* name, auto& field, const char*, const Limits&, const char*) {
    out << name << ": " << valueText(field) << "\n";
  });
  return out.str();
}

std::string formatParamsMarkdown(NodeParams params) {
  std::ostringstream out;
  visitParams(params, [&](const char* name, auto& field, const char* unit, const Limits& limits,
                          const char* meaning) {
    using T = std::decay_t<decltype(field)>;
    std::string range = "-";
    if constexpr (std::is_same_v<T, std::string>)
      range = limits.empty_ok ? "a path or empty" : "not empty";
    else if constexpr (!std::is_same_v<T, bool>)
      range = limits.text();
    out << "| `~" << name << "` | " << typeName<T>() << " | `" << valueText(field) << "` | "
        << (*unit ? unit : "-") << " | " << range << " | " << meaning << " |\n";
  });
  return out.str();
}

}  // namespace minor
