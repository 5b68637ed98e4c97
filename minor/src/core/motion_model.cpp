#include "minor/motion_model.h"

#include <algorithm>

#include <cmath>

namespace minor {

Pose2D sampleMotion(const Pose2D& pose, const Pose2D& delta, const MotionNoise& noise, Rng* rng) {
  const double trans = std::hypot(delta.x, delta.y);
  // Decompose into rotate - translate - rotate; a pure turn has no rot1.
  const double rot1 = trans > 1e-6 ? std::atan2(delta.y, delta.x) : 0.0;
  const double rot2 = normalizeAngle(delta.theta - rot1);
  // Driving backwards is a forward motion with rot1 flipped by pi; take the
  // smaller angle so that reversing does not count as a half turn of noise.
  const double r1 = std::min(std::abs(rot1), std::abs(normalizeAngle(rot1 - kPi)));
  const double r2 = std::min(std::abs(rot2), std::abs(normalizeAngle(rot2 - kPi)));
  if (trans < 1e-6 && std::abs(delta.theta) < 1e-6)
    return pose.compose(delta);

  const double sd_rot1 =
      std::sqrt(noise.rot_from_rot * r1 * r1 + noise.rot_from_trans * trans * trans);
  const double sd_trans = std::sqrt(noise.trans_from_trans * trans * trans +
                                    noise.trans_from_rot * (r1 * r1 + r2 * r2));
  const double sd_rot2 =
      std::sqrt(noise.rot_from_rot * r2 * r2 + noise.rot_from_trans * trans * trans);
  const double n_rot1 = rot1 - rng->normal(sd_rot1);
  const double n_trans = trans - rng->normal(sd_trans);
  const double n_rot2 = rot2 - rng->normal(sd_rot2);
  const Pose2D noisy(n_trans * std::cos(n_rot1), n_trans * std::sin(n_rot1),
                     normalizeAngle(n_rot1 + n_rot2));
  return pose.compose(noisy);
}

MatchPrior motionPrior(const MotionNoise& noise, const Pose2D& predicted, const Pose2D& delta,
                       double min_xy, double min_theta) {
  const double t = std::hypot(delta.x, delta.y), r = std::abs(delta.theta);
  MatchPrior prior;
  prior.mean = predicted;
  prior.sigma_xy = std::max(
      min_xy, 3.0 * std::sqrt(noise.trans_from_trans * t * t + noise.trans_from_rot * r * r));
  prior.sigma_theta = std::max(
      min_theta, 3.0 * std::sqrt(noise.rot_from_rot * r * r + noise.rot_from_trans * t * t));
  return prior;
}

}  // namespace minor
