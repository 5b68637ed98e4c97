// The map users see, kept up to date with the best particle's history as the run
// goes: each scan is cast once and re-cast only when its pose changes (another
// lineage became the best, or an optimisation moved it), and the dense image an
// OccupancyGrid message carries is recomputed only where the counts changed. The
// cost of an update follows what is new, not the size of the map.
#pragma once

#include <vector>

#include "minor/map_export.h"
#include "minor/render_grid.h"
#include "minor/trajectory_map.h"

namespace minor {

class MapRenderer {
 public:
  MapRenderer(double resolution, const RenderOptions& options);

  struct SyncStats {
    size_t cast = 0;     // scans cast (new ones and moved ones)
    size_t removed = 0;  // casts taken back (moved or no longer in the history)
  };
  /// Makes the render show `scans` (the best history, oldest first): a scan that
  /// is already cast from the same pose, or one whose points would move by less
  /// than a quarter of a cell, stays as it is; any other is (re-)cast.
  SyncStats sync(const std::vector<PosedScan>& scans);

  const RenderGrid& grid() const { return grid_; }
  /// Occupancy over the cells reached, with slack around them so that it grows
  /// rarely (cells outside them are -1): what the OccupancyGrid message carries,
  /// brought up to date where the counts changed since the last call.
  const DenseMap& image();
  /// The image's cells, to be swapped into a message and back without a copy
  /// (call image() first; give the vector back unchanged in size).
  std::vector<int8_t>& imageCells() { return image_.occupancy; }
  /// The scans cast, with the poses they were cast from (oldest first).
  const std::vector<PosedScan>& cast() const { return cast_; }
  size_t bytes() const;
  void clear();

 private:
  void growImage(int x0, int y0, int x1, int y1);
  void refresh(int x0, int y0, int x1, int y1);

  RenderGrid grid_;
  std::vector<PosedScan> cast_;
  std::vector<float> reach_;  // per cast scan: its farthest point from the base (m)
  DenseMap image_;
  int image_x0_ = 0, image_y0_ = 0;  // the cell at image_'s (0, 0)
};

}  // namespace minor
