#include "minor/odometry_fusion.h"

#include <cmath>

namespace minor {

FreeDirection weakestDirection(const std::array<double, 9>& h) {
  // The symmetric 2x2 block [a b; b c] in closed form.
  const double a = h[0], b = 0.5 * (h[1] + h[3]), c = h[4];
  FreeDirection d;
  if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(c))
    return d;
  const double mean = 0.5 * (a + c), half = std::hypot(0.5 * (a - c), b);
  d.weakest = mean - half;
  d.strongest = mean + half;
  // The eigenvector of the smaller eigenvalue: (b, weakest - a) or
  // (weakest - c, b), whichever is the better conditioned.
  double vx = b, vy = d.weakest - a;
  if (std::hypot(vx, vy) < std::hypot(d.weakest - c, b)) {
    vx = d.weakest - c;
    vy = b;
  }
  const double n = std::hypot(vx, vy);
  if (n > 0.0) {
    d.dx = vx / n;
    d.dy = vy / n;
  } else if (a > c) {  // isotropic or diagonal: the axis with less curvature
    d.dx = 0.0;
    d.dy = 1.0;
  }
  return d;
}

Pose2D fuseFreeDirection(const Pose2D& matched, const std::array<double, 9>& information,
                         const Pose2D& predicted, const OdometryFusionOptions& options) {
  const FreeDirection f = weakestDirection(information);
  if (!(f.strongest > 0.0) || !(f.weakest < options.free_ratio * f.strongest))
    return matched;
  const double along = (predicted.x - matched.x) * f.dx + (predicted.y - matched.y) * f.dy;
  if (!std::isfinite(along))
    return matched;
  return Pose2D(matched.x + along * f.dx, matched.y + along * f.dy, matched.theta);
}

}  // namespace minor
