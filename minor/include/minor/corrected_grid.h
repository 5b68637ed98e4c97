// The matching grid of a history whose poses a pose-graph optimisation moves:
// kept between corrections, so that a correction rewrites only the tiles
// crossed by scans that moved, not the whole history.
#pragma once

#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "minor/map_update.h"
#include "minor/occupancy_grid.h"
#include "minor/pose2d.h"
#include "minor/trajectory_map.h"

namespace minor {

class CorrectedGrid {
 public:
  CorrectedGrid(double resolution, const MapUpdateOptions& options);

  /// What one update() did.
  struct Cost {
    size_t moved = 0;     // scans already in the grid that moved
    size_t added = 0;     // scans new to the grid
    size_t tiles = 0;     // tiles rebuilt
    size_t replayed = 0;  // scans written again into them
  };

  /// Brings the grid to `scans` at `poses` (one per update, oldest first; the
  /// scans of earlier calls keep their index). A scan whose pose changed since
  /// it was written makes the tiles it crossed and crosses now dirty; every
  /// dirty tile is rebuilt from all the scans crossing it, in order, and new
  /// scans are written into the others. A tile's cells depend only on the scans
  /// written into it and their order, so the grid is the one built from scratch
  /// from `poses`, bit for bit. A shorter history than the last call's starts
  /// over.
  Cost update(const std::vector<std::shared_ptr<const CompactScan>>& scans,
              const std::vector<Pose2D>& poses);

  const OccupancyGrid& grid() const { return grid_; }
  /// Forgets everything.
  void clear();

 private:
  static uint64_t key(int tx, int ty) {
    return (static_cast<uint64_t>(static_cast<uint32_t>(tx)) << 32) | static_cast<uint32_t>(ty);
  }
  void cross(uint32_t scan, const std::vector<std::pair<int, int>>& tiles);

  double resolution_;
  MapUpdateOptions options_;
  OccupancyGrid grid_;
  std::vector<Pose2D> written_;                              // the pose each scan is in the grid at
  std::vector<double> reach_;                                // m, its farthest point from the base
  std::vector<std::vector<std::pair<int, int>>> footprint_;  // the tiles it crosses there
  std::unordered_map<uint64_t, std::vector<uint32_t>> crossing_;  // per tile, its scans
};

}  // namespace minor
