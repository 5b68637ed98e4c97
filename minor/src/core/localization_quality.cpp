#include "minor/localization_quality.h"

#include <algorithm>
#include <cmath>

namespace minor {

double matchShare(const OccupancyGrid& map, const std::vector<Point2D>& points,
                  const Pose2D& pose) {
  if (points.empty())
    return 0.0;
  int on_wall = 0;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  for (const Point2D& p : points) {
    const int cx = map.cellIndex(c * p.x - s * p.y + pose.x);
    const int cy = map.cellIndex(s * p.x + c * p.y + pose.y);
    on_wall += map.observed(cx, cy) && map.value(cx, cy) < kCellUnknown;
  }
  return static_cast<double>(on_wall) / static_cast<double>(points.size());
}

LocalizationQuality assessQuality(const OccupancyGrid& map, const std::vector<Point2D>& points,
                                  const Pose2D& pose, const std::array<double, 9>& cov,
                                  const QualityOptions& options) {
  LocalizationQuality q;
  q.match = matchShare(map, points, pose);
  // The larger eigenvalue of the xy block.
  const double a = cov[0], b = cov[1], d = cov[4];
  const double largest = 0.5 * (a + d) + std::sqrt(0.25 * (a - d) * (a - d) + b * b);
  q.spread_xy = std::sqrt(std::max(0.0, largest));
  q.spread_theta = std::sqrt(std::max(0.0, cov[8]));
  const double spread = std::max(q.spread_xy / std::max(options.max_spread_xy, 1e-9),
                                 q.spread_theta / std::max(options.max_spread_theta, 1e-9));
  q.score = q.match * std::clamp(1.0 - 0.5 * spread, 0.0, 1.0);
  q.good = q.match >= options.min_match && spread <= 1.0;
  return q;
}

bool LostDetector::update(const LocalizationQuality& quality, double stamp) {
  if (quality.good) {
    bad_scans_ = 0;
    return lost_;  // lost ends only when a verified pose comes (reset)
  }
  if (bad_scans_++ == 0)
    bad_since_ = stamp;
  if (bad_scans_ >= options_.lost_after_scans && stamp - bad_since_ >= options_.lost_after)
    lost_ = true;
  return lost_;
}

void LostDetector::reset() {
  lost_ = false;
  bad_scans_ = 0;
  bad_since_ = 0.0;
}

}  // namespace minor
