// The localization node's own parameters, declared once (name, field, unit,
// limits, meaning) like slam_params.h; the scan, motion-model and matcher
// parameters are mapping's (slam_params.h), read from the same namespace.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "minor/localizer.h"
#include "param_source.h"
#include "slam_params.h"

namespace minor {

struct LocalizationParams {
  std::string map = "";  // the map's YAML file; required
  /// The start pose; NaN: none (a global search at start).
  double initial_pose_x = std::numeric_limits<double>::quiet_NaN();  // m
  double initial_pose_y = std::numeric_limits<double>::quiet_NaN();  // m
  double initial_pose_a = std::numeric_limits<double>::quiet_NaN();  // rad
  LocalizerOptions localizer;
  /// While lost, `pose` is still published with this much variance on x and y
  /// (and pi^2 on yaw), so that no consumer takes it for a confident pose.
  double lost_variance = 1e4;  // m^2
  bool use_minorgrid = false;

  LocalizationParams();
  bool hasInitialPose() const {
    return initial_pose_x == initial_pose_x && initial_pose_y == initial_pose_y &&
           initial_pose_a == initial_pose_a;
  }
};

/// Calls f(name, field, unit, limits, meaning) for every localization parameter.
template <typename F>
void visitLocalizationParams(LocalizationParams& p, F&& f) {
  LocalizerOptions& l = p.localizer;
  f("map", p.map, "", kAny,
    "the map to localize in: a map_server YAML (minor's save or another's)");
  f("use_minorgrid", p.use_minorgrid, "", kAny,
    "localize in the .minorgrid beside minor's save instead of its image");
  f("initial_pose_x", p.initial_pose_x, "m", Limits{-1e6, 1e6},
    "start pose x (unset: global search)");
  f("initial_pose_y", p.initial_pose_y, "m", Limits{-1e6, 1e6}, "start pose y");
  f("initial_pose_a", p.initial_pose_a, "rad", Limits{-1e6, 1e6}, "start pose yaw");
  f("localization_particles", l.particles, "", closed(1, 1000), "particles of the localizer");
  f("update_min_d", l.minimum_travel_distance, "m", closed(0.0, 10.0),
    "travel between two particle updates (amcl's name; default: mapping's "
    "minimum_travel_distance)");
  f("update_min_a", l.minimum_travel_heading, "rad", closed(0.0, 10.0),
    "turn between two particle updates (amcl's name; default: mapping's minimum_travel_heading)");
  f("seed_sigma_xy", l.seed_sigma_xy, "m", closed(0.0, 10.0),
    "spread of the particles around a verified or given pose");
  f("seed_sigma_theta", l.seed_sigma_theta, "rad", closed(0.0, 3.2), "the same in heading");
  f("max_correction_xy", l.max_correction_xy, "m", positive(10.0),
    "largest map->odom step per scan while tracking");
  f("max_correction_theta", l.max_correction_theta, "rad", positive(3.2),
    "largest map->odom turn per scan while tracking");
  f("search_travel", l.search_travel, "m", positive(100.0),
    "travel (or rad of turn) between two global searches while searching");
  f("global_resolution", l.global.search_resolution, "m", positive(2.0),
    "cell size of the whole-map search");
  f("global_max_range", l.global.max_range, "m", positive(1000.0),
    "hits farther than this are left out of the global search");
  f("global_window_scans", l.global.window_scans, "", closed(1, 100),
    "scans joined by odometry into one global search");
  f("global_min_score", l.global.min_score, "", closed(0.0, 1.0), "coarse score a candidate needs");
  f("global_min_fit", l.global.min_fine_score, "", closed(0.0, 1.0),
    "fit a verified pose needs on the map's cells");
  f("global_ambiguity", l.global.ambiguity, "", closed(0.0, 1.0),
    "another place scoring this share of the best makes the answer ambiguous");
  f("quality_min_match", l.quality.min_match, "", closed(0.0, 1.0),
    "share of the scan the map must explain for a good scan");
  f("quality_max_spread", l.quality.max_spread_xy, "m", positive(100.0),
    "particle spread beyond which a scan is bad");
  f("lost_after", l.quality.lost_after, "s", closed(0.0, 3600.0),
    "bad scans for this long (and 5 in a row) mean lost");
  f("lost_variance", p.lost_variance, "m^2", positive(1e12),
    "x and y variance of `pose` while lost");
}

/// Reads both tables (mapping's and this one) from `source`; the errors, if any.
std::vector<std::string> loadLocalizationParams(const ParamSource& source, NodeParams* node,
                                                LocalizationParams* params);

/// Names set in `source` that neither table knows.
std::vector<std::string> unknownLocalizationParams(const ParamSource& source);

/// The rows of the parameter table in docs/localization.md (as slam's,
/// formatParamsMarkdown): | `~name` | type | `default` | unit | range | meaning |
std::string formatLocalizationParamsMarkdown();

}  // namespace minor
