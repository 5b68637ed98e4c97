#include "param_source.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>

namespace minor {

double RosParamSource::get(const std::string& name, double fallback) const {
  double v = fallback;
  if (!nh_.getParam(name, v)) {
    int i = 0;
    if (nh_.getParam(name, i))
      v = i;  // `particles: 30` style integers for doubles
  }
  return v;
}

int RosParamSource::get(const std::string& name, int fallback) const {
  int v = fallback;
  nh_.getParam(name, v);
  return v;
}

bool RosParamSource::get(const std::string& name, bool fallback) const {
  bool v = fallback;
  nh_.getParam(name, v);
  return v;
}

std::string RosParamSource::get(const std::string& name, const std::string& fallback) const {
  std::string v = fallback;
  nh_.getParam(name, v);
  return v;
}

namespace {

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos)
    return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::string unquote(const std::string& s) {
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front())
    return s.substr(1, s.size() - 2);
  return s;
}

}  // namespace

bool MapParamSource::loadYaml(const std::string& path, std::string* error) {
  std::ifstream f(path);
  if (!f) {
    *error = path + ": cannot open";
    return false;
  }
  std::string line;
  int number = 0;
  while (std::getline(f, line)) {
    ++number;
    // Strip comments outside quotes (our config files keep values simple).
    const size_t hash = line.find(" #");
    if (hash != std::string::npos)
      line = line.substr(0, hash);
    if (!line.empty() && line[0] == '#')
      continue;
    if (trim(line).empty() || trim(line) == "---")
      continue;
    if (line[0] == ' ' || line[0] == '\t') {
      *error = path + ":" + std::to_string(number) + ": nested values are not supported here";
      return false;
    }
    const size_t colon = line.find(':');
    if (colon == std::string::npos) {
      *error = path + ":" + std::to_string(number) + ": expected 'name: value'";
      return false;
    }
    const std::string key = trim(line.substr(0, colon));
    const std::string value = unquote(trim(line.substr(colon + 1)));
    if (key.empty() || value.empty()) {
      *error = path + ":" + std::to_string(number) + ": expected 'name: value'";
      return false;
    }
    values_[key] = value;
  }
  return true;
}

double MapParamSource::get(const std::string& name, double fallback) const {
  const auto it = values_.find(name);
  if (it == values_.end())
    return fallback;
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  return end && *end == '\0' ? v : fallback;
}

int MapParamSource::get(const std::string& name, int fallback) const {
  const auto it = values_.find(name);
  if (it == values_.end())
    return fallback;
  char* end = nullptr;
  const long v = std::strtol(it->second.c_str(), &end, 10);
  return end && *end == '\0' ? static_cast<int>(v) : fallback;
}

bool MapParamSource::get(const std::string& name, bool fallback) const {
  const auto it = values_.find(name);
  if (it == values_.end())
    return fallback;
  std::string v = it->second;
  std::transform(v.begin(), v.end(), v.begin(), ::tolower);
  if (v == "true" || v == "1" || v == "yes")
    return true;
  if (v == "false" || v == "0" || v == "no")
    return false;
  return fallback;
}

std::string MapParamSource::get(const std::string& name, const std::string& fallback) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

}  // namespace minor
