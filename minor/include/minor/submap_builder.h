// The submaps loop closure matches against: the kept scans of a run of
// consecutive filter updates, cast in the frame of the first of them.
#pragma once

#include <vector>

#include "minor/laser_scan.h"
#include "minor/occupancy_grid.h"
#include "minor/pose2d.h"
#include "minor/render_grid.h"
#include "minor/trajectory_map.h"

namespace minor {

/// A submap in the frame of its first scan: the likelihood field of its hits, as
/// a grid whose cells are 0 on a hit and rise to unknown a few centimetres away
/// (what the search and the refinement match against), and the counts of its
/// rays (what it has seen).
struct Submap {
  OccupancyGrid field;
  RenderGrid reach;
};

/// The submap of `scans` (base poses in the map frame; scans may be null), in the
/// frame of the first one: only hits within `max_range` of the laser are used.
Submap buildSubmap(const std::vector<PosedScan>& scans, double max_range, double resolution);

/// The points of a kept scan within `max_range` of the laser, at least
/// `spacing` apart (base frame).
std::vector<Point2D> scanPointsWithin(const CompactScan& scan, double max_range, double spacing);

/// A kept scan as the map update takes it.
ScanPoints toScanPoints(const CompactScan& scan);

}  // namespace minor
