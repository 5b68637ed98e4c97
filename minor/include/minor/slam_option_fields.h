// Every field of SlamOptions by a dotted name, for what must list them all: the
// saved state writes them, and a resumed run compares the saved ones with its
// own. A field added to SlamOptions (or to one of its parts) belongs here too.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "minor/slam_options.h"

namespace minor {

/// Calls v(name, field) for every field of `o` (const or not).
template <typename Options, typename Visit>
void forEachOption(Options& o, Visit&& v) {
  v("particles", o.particles);
  v("resolution", o.resolution);
  v("resample_threshold", o.resample_threshold);
  v("weight_temperature", o.weight_temperature);
  v("match_temperature", o.match_temperature);
  v("prior_min_xy", o.prior_min_xy);
  v("prior_min_theta", o.prior_min_theta);
  v("match_prior", o.match_prior);
  v("odom_fusion", o.odom_fusion);
  v("use_odom", o.use_odom);
  v("predict_motion", o.predict_motion);
  v("seed", o.seed);
  v("threads", o.threads);
  v("minimum_travel_distance", o.minimum_travel_distance);
  v("minimum_travel_heading", o.minimum_travel_heading);
  v("track_skipped_scans", o.track_skipped_scans);
  v("max_odom_speed", o.max_odom_speed);
  v("max_odom_turn_rate", o.max_odom_turn_rate);
  v("map_share_distance", o.map_share_distance);
  v("scan.max_range", o.scan.max_range);
  v("scan.no_return_clear_range", o.scan.no_return_clear_range);
  v("scan.match_point_spacing", o.scan.match_point_spacing);
  v("map.hole_width", o.map.hole_width);
  v("map.quality", o.map.quality);
  v("map.no_return_quality", o.map.no_return_quality);
  v("loop.enabled", o.loop.enabled);
  v("loop.search_interval", o.loop.search_interval);
  v("loop.submap_size", o.loop.submap_size);
  v("loop.min_travel", o.loop.min_travel);
  v("loop.growth_xy", o.loop.growth_xy);
  v("loop.min_xy", o.loop.min_xy);
  v("loop.max_xy", o.loop.max_xy);
  v("loop.growth_theta", o.loop.growth_theta);
  v("loop.min_theta", o.loop.min_theta);
  v("loop.max_theta", o.loop.max_theta);
  v("loop.min_score", o.loop.min_score);
  v("loop.min_overlap", o.loop.min_overlap);
  v("loop.ambiguity", o.loop.ambiguity);
  v("loop.loss_scale", o.loop.loss_scale);
  v("loop.max_residual", o.loop.max_residual);
  v("loop.max_range", o.loop.max_range);
  v("loop.max_candidates", o.loop.max_candidates);
  v("loop.apply_delay", o.loop.apply_delay);
  v("loop.min_correction_xy", o.loop.min_correction_xy);
  v("loop.min_correction_theta", o.loop.min_correction_theta);
  v("loop.match_temperature", o.loop.match_temperature);
  for (auto* m : {&o.matcher, &o.tracker}) {
    const std::string p = m == &o.matcher ? "matcher." : "tracker.";
    v(p + "sigma_xy", m->sigma_xy);
    v(p + "sigma_theta", m->sigma_theta);
    v(p + "max_iterations", m->max_iterations);
    v(p + "failures_before_halving", m->failures_before_halving);
    v(p + "max_halvings", m->max_halvings);
    v(p + "coarse_halvings", m->coarse_halvings);
    v(p + "coarse_iterations", m->coarse_iterations);
    v(p + "coarse_point_stride", m->coarse_point_stride);
    v(p + "split_mutations", m->split_mutations);
  }
  v("motion.rot_from_rot", o.motion.rot_from_rot);
  v("motion.rot_from_trans", o.motion.rot_from_trans);
  v("motion.trans_from_trans", o.motion.trans_from_trans);
  v("motion.trans_from_rot", o.motion.trans_from_rot);
}

/// Every field as (name, value as text): exact (doubles in the fewest digits
/// that read back as the same number).
std::vector<std::pair<std::string, std::string>> optionTexts(const SlamOptions& o);

/// Sets the fields named in `texts`; names it does not know, and values it
/// cannot read, are listed in `unknown`. Fields not named keep their value.
void setOptionTexts(const std::vector<std::pair<std::string, std::string>>& texts, SlamOptions* o,
                    std::vector<std::string>* unknown);

}  // namespace minor
