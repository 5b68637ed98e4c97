// Every tunable of the core in one place, with the defaults the node ships.
// Defaults suit a TurtleBot3 burger with an LDS-01 (360 beams, 3.5 m).
#pragma once

#include <cstdint>

#include "minor/laser_scan.h"
#include "minor/map_update.h"
#include "minor/motion_model.h"
#include "minor/scan_matcher.h"

namespace minor {

/// The climb for scans between updates (ParticleFilter::track). They start
/// within a scan's motion of the answer, so the search begins at the fine level
/// with millimetre steps. On ACES 100 mutations place them as well as 150 or
/// 600 with the full schedule (short relations 0.0369 / 0.0367 / 0.0366 m).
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
  /// Over seeds 0-7, at 7: ACES 0.059-0.077 m (median 0.062), FR079 0.040 m on
  /// six seeds and 0.81 / 1.20 m on two; at 2: ACES median 0.061 but one seed
  /// 0.35 m, FR079 also six of eight; at 15 ACES bends (1.3-1.7 m).
  double weight_temperature = 7.0;
  /// With match_prior, in the climb: how far a fit may pull a match away from
  /// the odometry. At 10, FR079's stretches of odometry reporting forward motion
  /// while the robot reversed could not be overridden (2.6 m, every seed); at 5
  /// or below, poorly matched scans on ACES more often jumped off it (0.15-0.32 m
  /// in 2 of 4 seeds).
  double match_temperature = 7.0;
  /// With odometry, a particle whose match lands far from its odometry prediction
  /// loses weight as a Gaussian of three times the motion noise, at least this wide.
  double prior_min_xy = 0.1;     // m
  double prior_min_theta = 0.1;  // rad
  /// With odometry, the hill climbing maximises the posterior (fit plus the
  /// motion prior above) rather than the fit alone (the report's Algorithm 4).
  bool match_prior = true;
  /// With odometry, motion noise is sampled from `motion`; without, every particle
  /// starts its search where it was.
  bool use_odom = true;
  /// Without odometry, start each particle's search where its own last motion
  /// (constant velocity) would take it, rather than where it was (the report's
  /// choice, kept as the default).
  bool predict_motion = false;
  uint64_t seed = 0;
  int threads = 0;  // 0: one per hardware thread

  ScanOptions scan;
  MapUpdateOptions map;
  ScanMatcherOptions matcher;
  ScanMatcherOptions tracker = trackerDefaults();
  MotionNoise motion;
};

}  // namespace minor
