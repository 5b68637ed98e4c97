// The evidence behind the map users see: per cell, how many beams ended in it
// (hits) and how many reached it (visits), in 64 x 64-cell tiles that exist only
// where beams went. Scans are added and removed exactly, so that a scan whose pose
// changed is re-cast on its own instead of the whole map being drawn again.
#pragma once

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "minor/map_export.h"
#include "minor/occupancy_grid.h"
#include "minor/pose2d.h"
#include "minor/tile_array.h"
#include "minor/trajectory_map.h"

namespace minor {

/// Counts of one tile. 16 bits each; a count that reached 65535 stays there, so
/// only cells seen more than 65535 times can differ from a full re-render after a
/// removal (their hit share is then far from any threshold).
struct RenderTile {
  uint16_t hits[kTileCells] = {};
  uint16_t visits[kTileCells] = {};
};

class RenderGrid {
 public:
  RenderGrid(double resolution, const RenderOptions& options);

  double resolution() const { return resolution_; }
  const RenderOptions& options() const { return options_; }

  /// Casts a scan from `pose` (the base in the map): every ray counts a visit in
  /// each cell it crosses and a hit in the cell it ends in (no-return rays: visits
  /// only). remove() takes back exactly what add() counted.
  void add(const Pose2D& pose, const CompactScan& scan) { cast(pose, scan, +1); }
  void remove(const Pose2D& pose, const CompactScan& scan) { cast(pose, scan, -1); }

  uint16_t hits(int cx, int cy) const;
  uint16_t visits(int cx, int cy) const;
  /// 100 occupied, 0 free, -1 never reached (see RenderOptions for the rule).
  int8_t occupancy(int cx, int cy) const;
  /// Occupancy of cells [x0, x0 + n) of row y.
  void row(int y, int x0, int n, int8_t* out) const;

  /// Inclusive cell bounds of the cells reached; false when nothing was. Kept
  /// as rays are cast, so cheap unless scans were removed since the last call
  /// (then every tile is looked at once).
  bool bounds(int* x0, int* y0, int* x1, int* y1) const;
  /// A box that holds every cell reached since the last clear(): bounds() as
  /// long as nothing was removed, possibly larger after; always cheap.
  bool reachedBox(int* x0, int* y0, int* x1, int* y1) const;

  /// The tiles whose counts changed since the last call, in tile coordinates.
  std::vector<std::pair<int, int>> takeChanged();

  /// Calls f(tx, ty) for every tile held.
  template <typename F>
  void forEachTile(F&& f) const {
    tiles_.forEach([&](int tx, int ty, const std::unique_ptr<RenderTile>&) { f(tx, ty); });
  }

  size_t tileCount() const;
  size_t bytes() const;
  void clear();

 private:
  void cast(const Pose2D& pose, const CompactScan& scan, int sign);
  RenderTile* writable(int tx, int ty);
  const RenderTile* tile(int cx, int cy) const {
    const std::unique_ptr<RenderTile>* t = tiles_.find(cx >> kTileBits, cy >> kTileBits);
    return t ? t->get() : nullptr;
  }

  double resolution_, inv_resolution_;
  RenderOptions options_;
  TileArray<std::unique_ptr<RenderTile>> tiles_;
  TileArray<char> changed_;  // non-zero where a tile changed since takeChanged()
  std::vector<std::pair<int, int>> changed_list_;
  // The box of the cells reached, grown as rays go; after a removal it may be too
  // large until bounds() recomputes it.
  mutable int reach_x0_ = 0, reach_y0_ = 0, reach_x1_ = -1, reach_y1_ = -1;
  mutable bool reach_stale_ = false;
};

/// A dense box of occupancy over a grid's reached cells (plus options.margin):
/// what a test compares. `observed` is set, `raw` empty.
DenseMap denseOccupancy(const RenderGrid& grid);

/// The same box, row by row, for the file writers: nothing dense is made.
OccupancyRows occupancyRows(const RenderGrid& grid);

}  // namespace minor
