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
  tx0_ = ty0_ = ntx_ = nty_ = 0;
}

void OccupancyGrid::reserve(int min_cx, int min_cy, int max_cx, int max_cy) {
  const int tx_lo = min_cx >> kTileBits, ty_lo = min_cy >> kTileBits;
  const int tx_hi = max_cx >> kTileBits, ty_hi = max_cy >> kTileBits;
  if (ntx_ > 0 && tx_lo >= tx0_ && ty_lo >= ty0_ && tx_hi < tx0_ + ntx_ && ty_hi < ty0_ + nty_)
    return;
  int nx0 = tx_lo, ny0 = ty_lo, nx1 = tx_hi, ny1 = ty_hi;
  if (ntx_ > 0) {
    nx0 = std::min(nx0, tx0_);
    ny0 = std::min(ny0, ty0_);
    nx1 = std::max(nx1, tx0_ + ntx_ - 1);
    ny1 = std::max(ny1, ty0_ + nty_ - 1);
    // Grow with slack so that a robot driving off the edge reallocates rarely.
    const int slack_x = std::max(2, (nx1 - nx0 + 1) / 4),
              slack_y = std::max(2, (ny1 - ny0 + 1) / 4);
    if (nx0 < tx0_)
      nx0 -= slack_x;
    if (ny0 < ty0_)
      ny0 -= slack_y;
    if (nx1 >= tx0_ + ntx_)
      nx1 += slack_x;
    if (ny1 >= ty0_ + nty_)
      ny1 += slack_y;
  }
  const int w = nx1 - nx0 + 1, h = ny1 - ny0 + 1;
  std::vector<std::shared_ptr<Tile>> grown(static_cast<size_t>(w) * h);
  for (int ty = 0; ty < nty_; ++ty)
    for (int tx = 0; tx < ntx_; ++tx)
      grown[static_cast<size_t>(ty + ty0_ - ny0) * w + (tx + tx0_ - nx0)] =
          std::move(tiles_[static_cast<size_t>(ty) * ntx_ + tx]);
  tiles_ = std::move(grown);
  tx0_ = nx0;
  ty0_ = ny0;
  ntx_ = w;
  nty_ = h;
}

Tile* OccupancyGrid::writableTile(int cx, int cy) {
  reserve(cx, cy, cx, cy);
  auto& slot =
      tiles_[static_cast<size_t>((cy >> kTileBits) - ty0_) * ntx_ + ((cx >> kTileBits) - tx0_)];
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
  const int tx_lo = std::max(min_cx >> kTileBits, tx0_),
            ty_lo = std::max(min_cy >> kTileBits, ty0_);
  const int tx_hi = std::min(max_cx >> kTileBits, tx0_ + ntx_ - 1);
  const int ty_hi = std::min(max_cy >> kTileBits, ty0_ + nty_ - 1);
  for (int ty = ty_lo; ty <= ty_hi; ++ty)
    for (int tx = tx_lo; tx <= tx_hi; ++tx) {
      auto& t = tiles_[static_cast<size_t>(ty - ty0_) * ntx_ + (tx - tx0_)];
      if (!t || !t->coarseStale())
        continue;
      // Only a copy made between a write and its refresh can share a stale tile.
      if (t.use_count() > 1)
        t = std::make_shared<Tile>(*t);
      t->refreshCoarse();
    }
}

bool OccupancyGrid::bounds(int* min_cx, int* min_cy, int* max_cx, int* max_cy) const {
  int lo_x = 0, lo_y = 0, hi_x = -1, hi_y = -1;
  bool any = false;
  for (int ty = 0; ty < nty_; ++ty)
    for (int tx = 0; tx < ntx_; ++tx) {
      if (!tiles_[static_cast<size_t>(ty) * ntx_ + tx])
        continue;
      const int x = tx + tx0_, y = ty + ty0_;
      if (!any) {
        lo_x = hi_x = x;
        lo_y = hi_y = y;
        any = true;
      }
      lo_x = std::min(lo_x, x);
      lo_y = std::min(lo_y, y);
      hi_x = std::max(hi_x, x);
      hi_y = std::max(hi_y, y);
    }
  if (!any)
    return false;
  *min_cx = lo_x << kTileBits;
  *min_cy = lo_y << kTileBits;
  *max_cx = ((hi_x + 1) << kTileBits) - 1;
  *max_cy = ((hi_y + 1) << kTileBits) - 1;
  return true;
}

size_t OccupancyGrid::tileCount() const {
  return static_cast<size_t>(
      std::count_if(tiles_.begin(), tiles_.end(), [](const auto& t) { return t != nullptr; }));
}

size_t OccupancyGrid::sharedTileCount() const {
  return static_cast<size_t>(std::count_if(tiles_.begin(), tiles_.end(),
                                           [](const auto& t) { return t && t.use_count() > 1; }));
}

bool OccupancyGrid::sharesTileWith(const OccupancyGrid& other, int cx, int cy) const {
  const Tile* a = tile(cx, cy);
  return a != nullptr && a == other.tile(cx, cy);
}

}  // namespace minor
