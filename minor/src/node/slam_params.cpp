#include "slam_params.h"

#include <sstream>

namespace minor {

NodeParams::NodeParams() {
  // Node defaults that differ from the core's bare defaults.
  slam.scan.match_point_spacing = 0.05;
  slam.scan.no_return_clear_range = 2.0;
}

namespace {

template <typename T>
void read(const ParamSource& src, const char* name, T& field) {
  field = src.get(name, field);
}

}  // namespace

std::string loadParams(const ParamSource& source, NodeParams* p) {
  visitParams(*p, [&](const char* name, auto& field, const char*, const char*) {
    read(source, name, field);
  });
  p->slam.seed = static_cast<uint64_t>(p->seed);
  p->slam.matcher.sigma_theta = p->sigma_theta_deg * kPi / 180.0;
  std::ostringstream err;
  if (p->slam.particles < 1)
    err << "particles must be >= 1; ";
  if (p->slam.resolution <= 0.0)
    err << "resolution must be > 0; ";
  if (p->slam.matcher.max_iterations < 0)
    err << "max_iterations must be >= 0; ";
  if (p->slam.map.quality <= 0.0 || p->slam.map.quality > 1.0)
    err << "map_quality must be in (0, 1]; ";
  if (p->slam.weight_temperature <= 0.0)
    err << "weight_temperature must be > 0; ";
  if (p->slam.match_temperature <= 0.0)
    err << "match_temperature must be > 0; ";
  if (p->transform_publish_period <= 0.0)
    err << "transform_publish_period must be > 0; ";
  if (p->map_update_interval <= 0.0)
    err << "map_update_interval must be > 0; ";
  if (p->scan_queue_size < 1)
    err << "scan_queue_size must be >= 1; ";
  return err.str();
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
  visitParams(params, [&](const char* name, auto& field, const char*, const char*) {
    out << name << ": ";
    if constexpr (std::is_same_v<std::decay_t<decltype(field)>, bool>)
      out << (field ? "true" : "false");
    else
      out << field;
    out << "\n";
  });
  return out.str();
}

}  // namespace minor

namespace minor {

std::string formatParamsMarkdown(NodeParams params) {
  std::ostringstream out;
  visitParams(params, [&](const char* name, auto& field, const char* unit, const char* meaning) {
    using T = std::decay_t<decltype(field)>;
    const char* type = std::is_same_v<T, bool>          ? "bool"
                       : std::is_same_v<T, int>         ? "int"
                       : std::is_same_v<T, std::string> ? "string"
                                                        : "double";
    out << "| `~" << name << "` | " << type << " | `";
    if constexpr (std::is_same_v<T, bool>)
      out << (field ? "true" : "false");
    else
      out << field;
    out << "` | " << (*unit ? unit : "-") << " | " << meaning << " |\n";
  });
  return out.str();
}

}  // namespace minor
