// The sensor model of report Algorithm 3 (TinySLAM's distance of a scan to a map).
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "minor/occupancy_grid.h"
#include "minor/pose2d.h"

namespace minor {

/// A scan's fit: the mean cell value at the beam end points, times 1024. Lower is
/// better. A scan with no valid point gets kNoFit; the climb never moves to one.
struct ScanFit {
  static constexpr int64_t kNoFit = std::numeric_limits<int64_t>::max();
  int64_t value = kNoFit;
  int points = 0;

  bool valid() const { return points > 0; }
  /// The mean cell value in [0, 1]: 0 when every end point lies on an obstacle.
  double normalized() const {
    return valid() ? static_cast<double>(value) / (1024.0 * kCellFree) : 1.0;
  }
};

/// Scores points given in the base frame, placed at `pose` in the grid.
ScanFit scoreScan(const OccupancyGrid& grid, const std::vector<Point2D>& points,
                  const Pose2D& pose);

/// The map's value at a map-frame point as the fit sees it (bilinear between cell
/// centres), normalised: 0 occupied, 1 free.
double interpolatedValue(const OccupancyGrid& grid, double x, double y);

/// The same on the grid's coarse level (see OccupancyGrid::coarseValue), using
/// every `stride`-th point: a smooth, wide-basined fit for a first, rough search.
ScanFit scoreScanCoarse(const OccupancyGrid& grid, const std::vector<Point2D>& points,
                        const Pose2D& pose, int stride = 1);

}  // namespace minor
