#include "slam_params.h"

#include "slam_state_io.h"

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

std::vector<std::string> loadParams(const ParamSource& source, NodeParams* p) {
  std::vector<std::string> errors;
  visitParams(
      *p, [&](const char* name, auto& field, const char* unit, const Limits& limits, const char*) {
        readDeclaredParam(source, name, field, unit, limits, &errors);
      });
  std::string why;
  Pose2D pose;
  if (!p->resume_pose.empty() && !parsePose(p->resume_pose, &pose, &why))
    errors.push_back("resume_pose: " + why);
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
    out << name << ": " << paramValueText(field) << "\n";
  });
  return out.str();
}

std::string formatParamsMarkdown(NodeParams params) {
  std::ostringstream out;
  visitParams(params, [&](const char* name, auto& field, const char* unit, const Limits& limits,
                          const char* meaning) {
    out << paramMarkdownRow(name, field, unit, limits, meaning);
  });
  return out.str();
}

}  // namespace minor
