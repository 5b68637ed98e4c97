// The published map: every scan of the best particle's history, re-cast from the
// pose that particle holds for it, counting hits and pass-throughs per cell (as
// GMapping renders its map). TinySLAM's own grid, with its V-shaped holes, is the
// matching aid; this is the map users see, with walls as thin as the laser allows.
#pragma once

#include <memory>
#include <vector>

#include "minor/laser_scan.h"
#include "minor/map_export.h"
#include "minor/pose2d.h"

namespace minor {

/// A scan kept for rendering: end points in the base frame, in single precision.
struct CompactScan {
  float origin_x = 0.0f, origin_y = 0.0f;  // laser position in the base frame, m
  std::vector<float> hits;                 // x0, y0, x1, y1, ... (m)
  std::vector<float> clears;               // ends of free-space rays, same layout

  size_t bytes() const { return sizeof(*this) + (hits.size() + clears.size()) * sizeof(float); }
};

CompactScan compactScan(const ScanPoints& points);

struct PosedScan {
  Pose2D pose;  // base in the map frame
  std::shared_ptr<const CompactScan> scan;
};

struct RenderOptions {
  /// A cell hit by at least this share of the beams that reached it is occupied
  /// (GMapping's occ_thresh).
  double occupied_threshold = 0.25;
  /// Range noise spreads a wall's hits over a few cells; a cell stays occupied only
  /// if it holds at least this share of the most hits within `peak_radius` cells,
  /// which keeps the wall's core and drops its noisy fringe (0 disables).
  double peak_fraction = 0.4;
  int peak_radius = 2;
  int margin = 1;  // cells of border
};

/// Occupancy 100 / 0 / -1 (occupied, free, never reached) over the scans' extent,
/// cast into a RenderGrid at once; `observed` is set, `raw` left empty (the
/// TinySLAM values live in the grid).
DenseMap renderMap(const std::vector<PosedScan>& scans, double resolution,
                   const RenderOptions& options = RenderOptions());

}  // namespace minor
