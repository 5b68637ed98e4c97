#include "minor/pose_covariance.h"

#include <cmath>

namespace minor {

std::array<double, 9> weightedCovariance(const std::vector<Pose2D>& poses,
                                         const std::vector<double>& weights) {
  double mx = 0, my = 0, sc = 0, ss = 0;
  for (size_t i = 0; i < poses.size() && i < weights.size(); ++i) {
    mx += weights[i] * poses[i].x;
    my += weights[i] * poses[i].y;
    sc += weights[i] * std::cos(poses[i].theta);
    ss += weights[i] * std::sin(poses[i].theta);
  }
  const double mt = std::atan2(ss, sc);
  std::array<double, 9> c{};
  for (size_t i = 0; i < poses.size() && i < weights.size(); ++i) {
    const double d[3] = {poses[i].x - mx, poses[i].y - my, normalizeAngle(poses[i].theta - mt)};
    for (size_t r = 0; r < 3; ++r)
      for (size_t k = 0; k < 3; ++k)
        c[r * 3 + k] += weights[i] * d[r] * d[k];
  }
  return c;
}

}  // namespace minor
