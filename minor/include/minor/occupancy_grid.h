// A growable occupancy grid in TinySLAM's convention, stored as reference-counted
// tiles so that particles can share everything they have not changed.
#pragma once

#include <atomic>
#include <climits>
#include <cstdint>
#include <memory>
#include <vector>

#include "minor/tile_array.h"

namespace minor {

/// Cell values are the belief that a cell is free, TinySLAM-style: 0 is certainly
/// occupied, 65535 certainly free, and every cell starts at the midpoint.
constexpr uint16_t kCellOccupied = 0;
constexpr uint16_t kCellFree = 65535;
constexpr uint16_t kCellUnknown = 32768;

constexpr int kTileBits = 6;  // 64 x 64 cells per tile
constexpr int kTileSize = 1 << kTileBits;
constexpr int kTileMask = kTileSize - 1;
constexpr int kTileCells = kTileSize * kTileSize;

/// The coarse level keeps the darkest value of each 4 x 4 block of cells: walls
/// dilated by a few cells give the scan matcher a wide basin to start in.
constexpr int kCoarseBits = 2;
constexpr int kCoarseFactor = 1 << kCoarseBits;
constexpr int kCoarseTileSize = kTileSize >> kCoarseBits;  // coarse cells per tile side
constexpr int kCoarseTileMask = kCoarseTileSize - 1;
constexpr int kCoarseTileCells = kCoarseTileSize * kCoarseTileSize;

struct Tile {
  uint16_t cells[kTileCells];
  uint16_t coarse[kCoarseTileSize * kCoarseTileSize];
  uint64_t observed[kTileCells / 64];                 // one bit per cell: ever written?
  uint64_t coarse_stale[kCoarseTileCells / 64] = {};  // coarse cells written since computed

  Tile();
  /// Recomputes the coarse cells marked stale from `cells`, and clears the marks.
  void refreshCoarse();
  bool coarseStale() const {
    return (coarse_stale[0] | coarse_stale[1] | coarse_stale[2] | coarse_stale[3]) != 0;
  }
};

/// Integer cell coordinates are global: cell (i, j) covers
/// [i * resolution, (i + 1) * resolution) x [j * resolution, (j + 1) * resolution)
/// in the map frame. Copying a grid copies tile references, not cells; a shared
/// tile is cloned the first time the copy writes into it.
class OccupancyGrid {
 public:
  explicit OccupancyGrid(double resolution = 0.05);

  double resolution() const { return resolution_; }
  double inverseResolution() const { return inv_resolution_; }

  /// The cell that contains a map-frame point.
  int cellIndex(double coordinate) const {
    return static_cast<int>(coordinate * inv_resolution_ + kIndexOffset) - kIndexOffsetInt;
  }

  uint16_t value(int cx, int cy) const {
    const Tile* t = tile(cx, cy);
    return t ? t->cells[cellOffset(cx, cy)] : kCellUnknown;
  }

  bool observed(int cx, int cy) const {
    const Tile* t = tile(cx, cy);
    if (!t)
      return false;
    const int o = cellOffset(cx, cy);
    return (t->observed[o >> 6] >> (o & 63)) & 1U;
  }

  /// The coarse level: the darkest cell of the 4 x 4 block (qx, qy), i.e. of cells
  /// [4 qx, 4 qx + 4) x [4 qy, 4 qy + 4). Only as fresh as the last refreshCoarse().
  uint16_t coarseValue(int qx, int qy) const {
    const Tile* t = tile(qx << kCoarseBits, qy << kCoarseBits);
    return t ? t->coarse[coarseOffset(qx, qy)] : kCellUnknown;
  }

  /// Writable pointer to a cell: grows the grid and un-shares the tile as needed.
  /// Marks the cell observed and its tile's coarse level stale.
  uint16_t* mutableCell(int cx, int cy);

  /// The tile last written through a cursor: a ray's next cells are mostly in it,
  /// and it is already this grid's own. Valid while no other grid copies this one.
  struct WriteCursor {
    int tile_x = INT_MIN, tile_y = INT_MIN;
    Tile* tile = nullptr;
  };
  uint16_t* mutableCell(int cx, int cy, WriteCursor* cursor) {
    if ((cx >> kTileBits) != cursor->tile_x || (cy >> kTileBits) != cursor->tile_y) {
      cursor->tile_x = cx >> kTileBits;
      cursor->tile_y = cy >> kTileBits;
      cursor->tile = writableTile(cx, cy);
    }
    const int o = cellOffset(cx, cy);
    Tile* t = cursor->tile;
    t->coarse_stale[coarseBit(cx, cy) >> 6] |= uint64_t{1} << (coarseBit(cx, cy) & 63);
    t->observed[o >> 6] |= uint64_t{1} << (o & 63);
    return &t->cells[o];
  }

  /// Brings the coarse level of the tiles written since the last call up to date,
  /// within this box of cells (updateMap calls it for the box of its scan).
  void refreshCoarse(int min_cx, int min_cy, int max_cx, int max_cy);

  /// Makes sure the cells of this box are inside the grid's tile array.
  void reserve(int min_cx, int min_cy, int max_cx, int max_cy);

  /// Bounds (inclusive) of the allocated tiles, in cells; false if the grid is empty.
  bool bounds(int* min_cx, int* min_cy, int* max_cx, int* max_cy) const;

  /// Cells ever written (free or occupied, not unknown): the area explored is
  /// this times resolution^2.
  size_t observedCellCount() const;
  /// The area explored, m^2.
  double observedArea() const {
    return static_cast<double>(observedCellCount()) * resolution_ * resolution_;
  }
  /// Tiles allocated by this grid (shared ones included).
  size_t tileCount() const;
  /// How many of this grid's tiles are also referenced elsewhere.
  size_t sharedTileCount() const;
  /// True when both grids hold the same tile object for this cell.
  bool sharesTileWith(const OccupancyGrid& other, int cx, int cy) const;

  void clear();

  /// Takes `from`'s tiles (shared, not copied) wherever their centre lies farther
  /// than `radius` (m) from (x, y). Returns how many tiles it took.
  size_t adoptFarTiles(const OccupancyGrid& from, double x, double y, double radius);

  /// Makes tile (tx, ty) (tile coordinates) `from`'s, shared, or absent when
  /// `from` has none there.
  void takeTile(const OccupancyGrid& from, int tx, int ty);

  const Tile* tile(int cx, int cy) const {
    const std::shared_ptr<Tile>* t = tiles_.find(cx >> kTileBits, cy >> kTileBits);
    return t ? t->get() : nullptr;
  }

  static int cellOffset(int cx, int cy) {
    return ((cy & kTileMask) << kTileBits) | (cx & kTileMask);
  }
  /// Index of the coarse cell holding cell (cx, cy) within its tile.
  static int coarseBit(int cx, int cy) {
    return (((cy & kTileMask) >> kCoarseBits) << (kTileBits - kCoarseBits)) |
           ((cx & kTileMask) >> kCoarseBits);
  }
  static int coarseOffset(int qx, int qy) {
    return ((qy & kCoarseTileMask) << (kTileBits - kCoarseBits)) | (qx & kCoarseTileMask);
  }

 private:
  /// The tile of a cell, grown into the grid and made this grid's own.
  Tile* writableTile(int cx, int cy);
  // Keeps float-to-int conversion a truncation of a positive number, i.e. a floor.
  static constexpr double kIndexOffset = 1 << 24;
  static constexpr int kIndexOffsetInt = 1 << 24;

  double resolution_;
  double inv_resolution_;
  TileArray<std::shared_ptr<Tile>> tiles_;
};

}  // namespace minor
