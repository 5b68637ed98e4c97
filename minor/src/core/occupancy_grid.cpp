#include "minor/occupancy_grid.h"

#include <algorithm>
#include <cstring>

namespace minor {

Tile::Tile() {
  std::fill(std::begin(cells), std::end(cells), kCellUnknown);
  std::fill(std::begin(coarse), std::end(coarse), kCellUnknown);
  std::memset(observed, 0, sizeof(observed));
}

void Tile::refreshCoarse() {
  for (int w = 0; w < kCoarseTileCells / 64; ++w) {
    for (uint64_t bits = coarse_stale[w]; bits; bits &= bits - 1) {
      const int q = w * 64 + __builtin_ctzll(bits);
      const int qx = q & kCoarseTileMask, qy = q >> (kTileBits - kCoarseBits);
      uint16_t m = kCellFree;
      for (int y = 0; y < kCoarseFactor; ++y) {
        const uint16_t* c = &cells[((qy << kCoarseBits) + y) * kTileSize + (qx << kCoarseBits)];
        for (int x = 0; x < kCoarseFactor; ++x)
          m = std::min(m, c[x]);
      }
      coarse[q] = m;
    }
    coarse_stale[w] = 0;
  }
}

OccupancyGrid::OccupancyGrid(double resolution)
    : resolution_(resolution), inv_resolution_(1.0 / resolution) {}

void OccupancyGrid::clear() {
  tiles_.clear();
}

void OccupancyGrid::reserve(int min_cx, int min_cy, int max_cx, int max_cy) {
  tiles_.reserve(min_cx >> kTileBits, min_cy >> kTileBits, max_cx >> kTileBits,
                 max_cy >> kTileBits);
}

Tile* OccupancyGrid::writableTile(int cx, int cy) {
  auto& slot = tiles_.slot(cx >> kTileBits, cy >> kTileBits);
  if (!slot) {
    slot = std::make_shared<Tile>();
  } else if (slot.use_count() > 1) {
    slot = std::make_shared<Tile>(*slot);  // copy on write
  } else {
    // Another grid may have just released this tile on another thread; see its
    // writes (its last reads) before ours.
    std::atomic_thread_fence(std::memory_order_acquire);
  }
  return slot.get();
}

uint16_t* OccupancyGrid::mutableCell(int cx, int cy) {
  WriteCursor cursor;
  return mutableCell(cx, cy, &cursor);
}

void OccupancyGrid::refreshCoarse(int min_cx, int min_cy, int max_cx, int max_cy) {
  for (int ty = min_cy >> kTileBits; ty <= max_cy >> kTileBits; ++ty)
    for (int tx = min_cx >> kTileBits; tx <= max_cx >> kTileBits; ++tx) {
      const std::shared_ptr<Tile>* found = tiles_.find(tx, ty);
      if (!found || !*found || !(*found)->coarseStale())
        continue;
      auto& t = tiles_.slot(tx, ty);
      // Only a copy made between a write and its refresh can share a stale tile.
      if (t.use_count() > 1)
        t = std::make_shared<Tile>(*t);
      t->refreshCoarse();
    }
}

bool OccupancyGrid::bounds(int* min_cx, int* min_cy, int* max_cx, int* max_cy) const {
  int lo_x, lo_y, hi_x, hi_y;
  if (!tiles_.bounds(&lo_x, &lo_y, &hi_x, &hi_y))
    return false;
  *min_cx = lo_x << kTileBits;
  *min_cy = lo_y << kTileBits;
  *max_cx = ((hi_x + 1) << kTileBits) - 1;
  *max_cy = ((hi_y + 1) << kTileBits) - 1;
  return true;
}

size_t OccupancyGrid::observedCellCount() const {
  size_t n = 0;
  tiles_.forEach([&](int, int, const std::shared_ptr<Tile>& t) {
    for (const uint64_t word : t->observed)
      n += static_cast<size_t>(__builtin_popcountll(word));
  });
  return n;
}

size_t OccupancyGrid::tileCount() const {
  size_t n = 0;
  tiles_.forEach([&](int, int, const std::shared_ptr<Tile>&) { ++n; });
  return n;
}

size_t OccupancyGrid::sharedTileCount() const {
  size_t n = 0;
  tiles_.forEach([&](int, int, const std::shared_ptr<Tile>& t) { n += t.use_count() > 1; });
  return n;
}

size_t OccupancyGrid::adoptFarTiles(const OccupancyGrid& from, double x, double y, double radius) {
  size_t taken = 0;
  const double tile_m = kTileSize * resolution_, r2 = radius * radius;
  from.tiles_.forEach([&](int tx, int ty, const std::shared_ptr<Tile>& t) {
    const double dx = (tx + 0.5) * tile_m - x, dy = (ty + 0.5) * tile_m - y;
    if (dx * dx + dy * dy <= r2)
      return;
    std::shared_ptr<Tile>& mine = tiles_.slot(tx, ty);
    if (mine != t) {
      mine = t;
      ++taken;
    }
  });
  return taken;
}

void OccupancyGrid::takeTile(const OccupancyGrid& from, int tx, int ty) {
  const std::shared_ptr<Tile>* t = from.tiles_.find(tx, ty);
  if (t && *t)
    tiles_.slot(tx, ty) = *t;
  else if (tiles_.find(tx, ty))
    tiles_.slot(tx, ty).reset();
}

bool OccupancyGrid::sharesTileWith(const OccupancyGrid& other, int cx, int cy) const {
  const Tile* a = tile(cx, cy);
  return a != nullptr && a == other.tile(cx, cy);
}

}  // namespace minor
