// A growable 2D array of tile pointers: the layout both the matching grid and
// the render's counts use. Tiles exist only where something was written; the
// array of pointers spans their bounding box and grows with slack.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace minor {

template <typename Ptr>
class TileArray {
 public:
  /// The slot of tile (tx, ty), or null when outside the array.
  const Ptr* find(int tx, int ty) const {
    const int x = tx - tx0_, y = ty - ty0_;
    if (static_cast<unsigned>(x) >= static_cast<unsigned>(ntx_) ||
        static_cast<unsigned>(y) >= static_cast<unsigned>(nty_))
      return nullptr;
    return &tiles_[static_cast<size_t>(y) * ntx_ + x];
  }

  /// The slot of tile (tx, ty), growing the array to hold it.
  Ptr& slot(int tx, int ty) {
    reserve(tx, ty, tx, ty);
    return tiles_[static_cast<size_t>(ty - ty0_) * ntx_ + (tx - tx0_)];
  }

  /// Makes sure tiles [tx_lo, tx_hi] x [ty_lo, ty_hi] have slots.
  void reserve(int tx_lo, int ty_lo, int tx_hi, int ty_hi) {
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
    std::vector<Ptr> grown(static_cast<size_t>(w) * h);
    for (int y = 0; y < nty_; ++y)
      for (int x = 0; x < ntx_; ++x)
        grown[static_cast<size_t>(y + ty0_ - ny0) * w + (x + tx0_ - nx0)] =
            std::move(tiles_[static_cast<size_t>(y) * ntx_ + x]);
    tiles_ = std::move(grown);
    tx0_ = nx0;
    ty0_ = ny0;
    ntx_ = w;
    nty_ = h;
  }

  /// Calls f(tx, ty, ptr) for every slot holding a tile.
  template <typename F>
  void forEach(F&& f) const {
    for (int y = 0; y < nty_; ++y)
      for (int x = 0; x < ntx_; ++x) {
        const Ptr& p = tiles_[static_cast<size_t>(y) * ntx_ + x];
        if (p)
          f(x + tx0_, y + ty0_, p);
      }
  }
  template <typename F>
  void forEachMutable(F&& f) {
    for (int y = 0; y < nty_; ++y)
      for (int x = 0; x < ntx_; ++x) {
        Ptr& p = tiles_[static_cast<size_t>(y) * ntx_ + x];
        if (p)
          f(x + tx0_, y + ty0_, p);
      }
  }

  /// Tile coordinates (inclusive) of the tiles held; false when there are none.
  bool bounds(int* tx_lo, int* ty_lo, int* tx_hi, int* ty_hi) const {
    bool any = false;
    forEach([&](int x, int y, const Ptr&) {
      if (!any) {
        *tx_lo = *tx_hi = x;
        *ty_lo = *ty_hi = y;
        any = true;
      }
      *tx_lo = std::min(*tx_lo, x);
      *ty_lo = std::min(*ty_lo, y);
      *tx_hi = std::max(*tx_hi, x);
      *ty_hi = std::max(*ty_hi, y);
    });
    return any;
  }

  /// Slots of the array (held tiles or not): its own memory is this times a pointer.
  size_t slots() const { return tiles_.size(); }

  void clear() {
    tiles_.clear();
    tx0_ = ty0_ = ntx_ = nty_ = 0;
  }

 private:
  int tx0_ = 0, ty0_ = 0;  // tile coordinates of tiles_[0]
  int ntx_ = 0, nty_ = 0;
  std::vector<Ptr> tiles_;
};

}  // namespace minor
