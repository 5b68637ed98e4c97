// A declared parameter's allowed values (Limits) and the one way every declared
// parameter is read from a ParamSource: its type, its limits and the empty string
// checked alike for mapping's table (slam_params.h) and localization's
// (localization_params.h).
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <type_traits>
#include <vector>

#include "param_source.h"

namespace minor {

/// Ten significant digits: enough to give back every default exactly enough
/// (20 degrees in radians is 0.3490658504), short for the round ones.
inline std::string paramNumberText(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
}

/// A value as a YAML file (and the docs' tables) write it.
template <typename T>
std::string paramValueText(const T& v) {
  if constexpr (std::is_same_v<T, bool>)
    return v ? "true" : "false";
  else if constexpr (std::is_same_v<T, std::string>)
    return v.empty() ? "\"\"" : v;  // an empty YAML value would read as null
  else if constexpr (std::is_integral_v<T>)
    return std::to_string(v);
  else
    return paramNumberText(static_cast<double>(v));
}

template <typename T>
const char* paramTypeName() {
  return std::is_same_v<T, bool>          ? "bool"
         : std::is_same_v<T, int>         ? "int"
         : std::is_same_v<T, std::string> ? "string"
                                          : "double";
}

/// The values a number may take: [min, max], an open end excluding its bound.
/// Strings must not be empty (unless empty_ok); bools take either value.
struct Limits {
  double min = 0.0, max = 0.0;
  bool min_open = false, max_open = false;
  bool empty_ok = false;  // a string that may be empty (an optional file)

  bool admits(double v) const {
    return std::isfinite(v) && (min_open ? v > min : v >= min) && (max_open ? v < max : v <= max);
  }
  /// "[1, 10000]", "(0, 1]"
  std::string text() const {
    return std::string(min_open ? "(" : "[") + paramNumberText(min) + ", " + paramNumberText(max) +
           (max_open ? ")" : "]");
  }
};
inline Limits closed(double lo, double hi) {
  return {lo, hi, false, false};
}
/// (0, hi]
inline Limits positive(double hi) {
  return {0.0, hi, true, false};
}
inline const Limits kAny{};                                   // strings and bools
inline const Limits kOptional{0.0, 0.0, false, false, true};  // a string that may be empty

/// Reads the declared parameter `name` into `field` when `source` sets it. A
/// value of the wrong type, outside `limits`, or an empty string for a string
/// whose default is not empty (unless limits.empty_ok) is one message in
/// `errors` ("particles: 0 is outside [1, 10000]") and leaves `field` at its
/// default. A number whose default is NaN (unset, as a
/// start pose) may be set to NaN.
template <typename T>
void readDeclaredParam(const ParamSource& source, const char* name, T& field, const char* unit,
                       const Limits& limits, std::vector<std::string>* errors) {
  // Integers are read wide, so that a huge one is reported against its limits.
  using Read = std::conditional_t<std::is_same_v<T, int>, long long, T>;
  Read value = field;
  const std::string err = source.read(name, &value);
  if (!err.empty()) {
    errors->push_back(err);
    return;
  }
  if constexpr (std::is_same_v<T, std::string>) {
    // An empty default is the caller's to check (a required file, say).
    if (value.empty() && !limits.empty_ok && !field.empty()) {
      errors->push_back(std::string(name) + ": must not be empty");
      return;
    }
  } else if constexpr (!std::is_same_v<T, bool>) {
    const bool unset =
        std::isnan(static_cast<double>(value)) && std::isnan(static_cast<double>(field));
    if (!unset && !limits.admits(static_cast<double>(value))) {
      errors->push_back(std::string(name) + ": " + paramValueText(value) + (*unit ? " " : "") +
                        unit + " is outside " + limits.text());
      return;
    }
  }
  field = static_cast<T>(value);
}

/// One row of a docs parameter table:
/// | `~name` | type | `default` | unit | range | meaning |
/// A NaN default is written `unset`.
template <typename T>
std::string paramMarkdownRow(const char* name, const T& field, const char* unit,
                             const Limits& limits, const char* meaning) {
  std::string value = paramValueText(field), range = "-";
  if constexpr (std::is_same_v<T, std::string>) {
    range = limits.empty_ok ? "may be empty" : "not empty";
  } else if constexpr (!std::is_same_v<T, bool>) {
    range = limits.text();
    if (std::isnan(static_cast<double>(field))) {
      value = "unset";
      range += " or unset";
    }
  }
  return std::string("| `~") + name + "` | " + paramTypeName<T>() + " | `" + value + "` | " +
         (*unit ? unit : "-") + " | " + range + " | " + meaning + " |\n";
}

}  // namespace minor
