// Differential-drive odometry noise (report §3.3, eq. 2), in the rot-trans-rot form.
#pragma once

#include "minor/pose2d.h"
#include "minor/rng.h"
#include "minor/scan_matcher.h"

namespace minor {

/// Variance factors in amcl's odom_model_diff form: e.g. the translation noise has
/// standard deviation sqrt(trans_from_trans * d^2 + trans_from_rot * r^2). The
/// defaults are wide (about 30 % of a step): the spread is what lets particles
/// find the map that stays consistent.
struct MotionNoise {
  double rot_from_rot = 0.1;      // alpha1: (rad/rad)^2
  double rot_from_trans = 0.05;   // alpha2: rad^2/m^2
  double trans_from_trans = 0.1;  // alpha3: (m/m)^2
  double trans_from_rot = 0.02;   // alpha4: m^2/rad^2
};

/// Applies an odometry increment `delta` (the new odom pose in the old one's frame)
/// to `pose`, perturbed by noise drawn from `rng`. Motion below a few micrometres
/// or microradians adds no noise, so a robot at rest stays put.
Pose2D sampleMotion(const Pose2D& pose, const Pose2D& delta, const MotionNoise& noise, Rng* rng);

/// What a match may assume before it looks at the scan: the motion `delta`
/// predicted to end at `predicted`, spread by three sigmas of `noise`, never
/// narrower than `min_xy` (m) and `min_theta` (rad).
MatchPrior motionPrior(const MotionNoise& noise, const Pose2D& predicted, const Pose2D& delta,
                       double min_xy, double min_theta);

}  // namespace minor
