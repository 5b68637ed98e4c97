// Integrating a scan into an occupancy grid (report Algorithm 5, after TinySLAM).
#pragma once

#include <functional>
#include <utility>
#include <vector>

#include "minor/laser_scan.h"
#include "minor/occupancy_grid.h"
#include "minor/pose2d.h"

namespace minor {

/// The map spans at most this far from its origin in x and y (m); beams beyond it
/// are not mapped.
constexpr double kMaxMapRadius = 2000.0;

struct MapUpdateOptions {
  /// Width of the hole dug around each hit, TinySLAM's V-shaped profile (m).
  double hole_width = 0.3;
  /// Blend factor alpha of P' = (1 - alpha) P + alpha P(m|z) for hit rays (0..1).
  double quality = 0.1;
  /// Blend factor for the free-space rays of no-return beams (0..1).
  double no_return_quality = 0.05;
};

/// Blends one scan, seen from `pose` (the base frame in the map), into the grid.
/// Cells along each ray move toward free; within hole_width/2 before the hit the
/// target falls to occupied; past the hit it rises again but may only darken cells, so cells
/// behind an obstacle are never made free (the report's §6 limitation).
void updateMap(const ScanPoints& scan, const Pose2D& pose, const MapUpdateOptions& options,
               OccupancyGrid* grid);

/// updateMap writing only into the tiles (tile coordinates) for which `inside`
/// holds: the same cells get the same values as in a grid that took only the
/// scans written into their tile, in the same order.
void updateMapWithin(const ScanPoints& scan, const Pose2D& pose, const MapUpdateOptions& options,
                     const std::function<bool(int, int)>& inside, OccupancyGrid* grid);

/// The tiles (tile coordinates, sorted) holding a cell updateMap would write
/// for this scan in a grid of `resolution`.
std::vector<std::pair<int, int>> scanTiles(const ScanPoints& scan, const Pose2D& pose,
                                           const MapUpdateOptions& options, double resolution);

}  // namespace minor
