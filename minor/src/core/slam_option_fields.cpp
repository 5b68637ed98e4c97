#include "minor/slam_option_fields.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <map>

namespace minor {

namespace {

// The shortest text that reads back as exactly `v` (0.05, not 0.050000000000000003).
std::string toText(double v) {
  char buf[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v)
      break;
  }
  return buf;
}
std::string toText(int v) {
  return std::to_string(v);
}
std::string toText(uint64_t v) {
  return std::to_string(v);
}
std::string toText(bool v) {
  return v ? "true" : "false";
}

bool fromText(const std::string& s, double* v) {
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || errno == ERANGE)
    return false;
  *v = x;
  return true;
}
bool fromText(const std::string& s, int* v) {
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno == ERANGE || x < INT32_MIN || x > INT32_MAX)
    return false;
  *v = static_cast<int>(x);
  return true;
}
bool fromText(const std::string& s, uint64_t* v) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long x = std::strtoull(s.c_str(), &end, 10);
  if (s.empty() || s[0] == '-' || *end != '\0' || errno == ERANGE)
    return false;
  *v = x;
  return true;
}
bool fromText(const std::string& s, bool* v) {
  if (s != "true" && s != "false")
    return false;
  *v = s == "true";
  return true;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> optionTexts(const SlamOptions& o) {
  std::vector<std::pair<std::string, std::string>> out;
  forEachOption(o, [&](const std::string& name, const auto& value) {
    out.emplace_back(name, toText(value));
  });
  return out;
}

void setOptionTexts(const std::vector<std::pair<std::string, std::string>>& texts, SlamOptions* o,
                    std::vector<std::string>* unknown) {
  std::map<std::string, std::string> given(texts.begin(), texts.end());
  forEachOption(*o, [&](const std::string& name, auto& value) {
    const auto it = given.find(name);
    if (it == given.end())
      return;
    if (!fromText(it->second, &value) && unknown)
      unknown->push_back(name + " (unreadable value '" + it->second + "')");
    given.erase(it);
  });
  if (unknown)
    for (const auto& kv : given)
      unknown->push_back(kv.first);
}

}  // namespace minor
