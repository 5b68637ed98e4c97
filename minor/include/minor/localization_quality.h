// How well the robot is localized, as one figure from the match against the map
// and the particles' spread, and the detector that says "lost" when it stays bad.
#pragma once

#include <array>
#include <vector>

#include "minor/occupancy_grid.h"
#include "minor/pose2d.h"

namespace minor {

struct QualityOptions {
  /// A scan is matched well when at least this share of its points lands within
  /// a wall's hole of the map (closer to a wall than a quarter of the hole).
  double min_match = 0.35;
  /// The particles agree when they spread no wider than this (one standard deviation).
  double max_spread_xy = 0.25;     // m
  double max_spread_theta = 0.15;  // rad
  /// Bad for this long (s) and this many scans in a row: lost.
  double lost_after = 2.0;  // s
  int lost_after_scans = 5;
};

struct LocalizationQuality {
  double match = 0.0;         // share of the scan's points that the map explains, 0..1
  double spread_xy = 0.0;     // m, the larger standard deviation of the particles in the plane
  double spread_theta = 0.0;  // rad
  /// One figure, 0..1: `match`, scaled down as the spread nears its bound.
  double score = 0.0;
  bool good = false;
};

/// The share of `points` (base frame) at `pose` that fall on cells darker than
/// unknown, i.e. within the dug hole of a wall.
double matchShare(const OccupancyGrid& map, const std::vector<Point2D>& points, const Pose2D& pose);

/// The quality of a pose given its points and the particles' covariance (x, y,
/// theta, row-major).
LocalizationQuality assessQuality(const OccupancyGrid& map, const std::vector<Point2D>& points,
                                  const Pose2D& pose, const std::array<double, 9>& covariance,
                                  const QualityOptions& options);

/// Bad quality for a while means lost; one good scan ends a bad streak.
class LostDetector {
 public:
  explicit LostDetector(const QualityOptions& options) : options_(options) {}
  /// Feeds the quality of the scan at `stamp` (s); true while lost.
  bool update(const LocalizationQuality& quality, double stamp);
  bool lost() const { return lost_; }
  /// Found again (re-seeded): the streak starts over.
  void reset();

 private:
  QualityOptions options_;
  bool lost_ = false;
  int bad_scans_ = 0;
  double bad_since_ = 0.0;
};

}  // namespace minor
