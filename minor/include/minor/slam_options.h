// Every tunable of the core in one place, with the defaults the node ships.
// Defaults suit a TurtleBot3 burger with an LDS-01 (360 beams, 3.5 m).
#pragma once

#include <cstdint>

#include "minor/laser_scan.h"
#include "minor/loop_closer.h"
#include "minor/map_update.h"
#include "minor/motion_model.h"
#include "minor/scan_matcher.h"

namespace minor {

/// The climb for scans between updates (ParticleFilter::track). They start
/// within a scan's motion of the answer, so the search begins at the fine level
/// with millimetre steps.
inline ScanMatcherOptions trackerDefaults() {
  ScanMatcherOptions o;
  o.sigma_xy = 0.01;
  o.sigma_theta = 0.02;
  o.max_iterations = 100;
  o.failures_before_halving = 20;
  o.max_halvings = 1;
  o.coarse_halvings = 0;
  return o;
}

struct SlamOptions {
  int particles = 10;
  double resolution = 0.05;  // m/cell
  /// Resample when N_eff drops below this fraction of the particle count.
  double resample_threshold = 0.5;
  /// The sensor model as a log-likelihood is -n * fit / T, where fit is the
  /// normalised mean end-point value and n the number of match points; two uses,
  /// two temperatures (as GMapping separates its matcher's sigma from lsigma).
  /// In the particle weights: how sharply the fits tell the particles apart.
  double weight_temperature = 7.0;
  /// With match_prior, in the climb: how far a fit may pull a match away from
  /// the odometry.
  double match_temperature = 7.0;
  /// With odometry, a particle whose match lands far from its odometry prediction
  /// loses weight as a Gaussian of three times the motion noise, at least this wide.
  double prior_min_xy = 0.1;     // m
  double prior_min_theta = 0.1;  // rad
  /// With odometry, the hill climbing maximises the posterior (fit plus the
  /// motion prior above) rather than the fit alone (the report's Algorithm 4).
  bool match_prior = true;
  /// With odometry, a match's component along a direction its scan leaves free
  /// (a featureless corridor) is taken from the odometry prediction; elsewhere
  /// the match stands (see odometry_fusion.h). Off by default: not yet measured
  /// on the real logs in this form.
  bool odom_fusion = false;
  /// With odometry, motion noise is sampled from `motion`; without, every particle
  /// starts its search where it was.
  bool use_odom = true;
  /// Without odometry, start each particle's search where its own last motion
  /// (constant velocity) would take it, rather than where it was (the report's
  /// choice, kept as the default).
  bool predict_motion = false;
  uint64_t seed = 0;
  int threads = 0;  // 0: one per hardware thread
  /// With odometry, the filter is updated only after this much travel since the
  /// last update (0: every scan); the scans in between are gated.
  double minimum_travel_distance = 0.2;  // m
  double minimum_travel_heading = 0.2;   // rad
  /// Gated scans are matched on the best particle's map for the trajectory.
  bool track_skipped_scans = true;
  /// Odometry that moves faster than this between two scans is a fault (a
  /// driver reset, a bad message): the scan is dropped and odometry re-anchored
  /// so that the jump is neither mapped nor followed.
  double max_odom_speed = 10.0;      // m/s
  double max_odom_turn_rate = 10.0;  // rad/s
  /// Far behind the robot a particle's own map is not worth its memory: tiles
  /// farther than this from the best particle become the best particle's in
  /// every particle (shared, copy on write). 0 keeps every particle's own.
  double map_share_distance = 150.0;  // m

  ScanOptions scan;
  MapUpdateOptions map;
  LoopClosureOptions loop;
  ScanMatcherOptions matcher;
  ScanMatcherOptions tracker = trackerDefaults();
  MotionNoise motion;
};

}  // namespace minor
