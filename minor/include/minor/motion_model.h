// Differential-drive odometry noise (report §3.3, eq. 2), in the rot-trans-rot form.
#pragma once

#include "minor/pose2d.h"
#include "minor/rng.h"

namespace minor {

struct MotionNoise {
  double rot_from_rot = 0.1;      // alpha1: rad of rotation noise per rad turned
  double rot_from_trans = 0.05;   // alpha2: rad of rotation noise per m travelled
  double trans_from_trans = 0.1;  // alpha3: m of translation noise per m travelled
  double trans_from_rot = 0.02;   // alpha4: m of translation noise per rad turned
};

/// Applies an odometry increment `delta` (the new odom pose in the old one's frame)
/// to `pose`, perturbed by noise drawn from `rng`. Motion below a few micrometres
/// or microradians adds no noise, so a robot at rest stays put.
Pose2D sampleMotion(const Pose2D& pose, const Pose2D& delta, const MotionNoise& noise, Rng* rng);

}  // namespace minor
