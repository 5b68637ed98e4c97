#include "minor/render_grid.h"

#include <algorithm>
#include <cmath>

#include "minor/bresenham.h"
#include "minor/map_update.h"

namespace minor {

namespace {

inline int cellOf(double v, double inv) {
  return static_cast<int>(std::floor(v * inv));
}

// As updateMap does: what lies beyond the mappable area (or is NaN) is left out,
// so that one wild pose or beam cannot size the map.
inline bool inside(const Point2D& p) {
  return std::abs(p.x) <= kMaxMapRadius && std::abs(p.y) <= kMaxMapRadius;
}

inline void count(uint16_t* c, int sign) {
  if (*c == 0xFFFF)
    return;  // saturated: neither counts on nor back
  if (sign > 0)
    ++*c;
  else if (*c > 0)
    --*c;
}

}  // namespace

RenderGrid::RenderGrid(double resolution, const RenderOptions& options)
    : resolution_(resolution), inv_resolution_(1.0 / resolution), options_(options) {}

RenderTile* RenderGrid::writable(int tx, int ty) {
  auto& t = tiles_.slot(tx, ty);
  if (!t)
    t = std::make_unique<RenderTile>();
  char& mark = changed_.slot(tx, ty);
  if (!mark) {
    mark = 1;
    changed_list_.emplace_back(tx, ty);
  }
  return t.get();
}

void RenderGrid::cast(const Pose2D& pose, const CompactScan& scan, int sign) {
  const Point2D o = pose.transform({scan.origin_x, scan.origin_y});
  if (!inside(o))
    return;
  if (sign < 0)
    reach_stale_ = true;
  const int ox = cellOf(o.x, inv_resolution_), oy = cellOf(o.y, inv_resolution_);
  auto reach = [&](int x, int y) {
    if (sign < 0)
      return;
    if (reach_x1_ < reach_x0_) {
      reach_x0_ = reach_x1_ = x;
      reach_y0_ = reach_y1_ = y;
    }
    reach_x0_ = std::min(reach_x0_, x);
    reach_y0_ = std::min(reach_y0_, y);
    reach_x1_ = std::max(reach_x1_, x);
    reach_y1_ = std::max(reach_y1_, y);
  };
  // The tile the ray is in now: its next cells are mostly in the same one.
  int cur_tx = INT_MIN, cur_ty = INT_MIN;
  RenderTile* cur = nullptr;
  auto cell = [&](int x, int y) {
    if ((x >> kTileBits) != cur_tx || (y >> kTileBits) != cur_ty) {
      cur_tx = x >> kTileBits;
      cur_ty = y >> kTileBits;
      cur = writable(cur_tx, cur_ty);
    }
    return OccupancyGrid::cellOffset(x, y);
  };
  const std::vector<float>& h = scan.hits;
  for (size_t i = 0; i + 1 < h.size(); i += 2) {
    const Point2D e = pose.transform({h[i], h[i + 1]});
    if (!inside(e))
      continue;
    const int ex = cellOf(e.x, inv_resolution_), ey = cellOf(e.y, inv_resolution_);
    reach(ox, oy);  // a ray lies in the box of its two ends
    reach(ex, ey);
    traceLine(ox, oy, ex, ey, [&](int x, int y, int k, int last) {
      const int c = cell(x, y);
      count(&cur->visits[c], sign);
      if (k == last)
        count(&cur->hits[c], sign);
      return true;
    });
  }
  const std::vector<float>& f = scan.clears;
  for (size_t i = 0; i + 1 < f.size(); i += 2) {
    const Point2D e = pose.transform({f[i], f[i + 1]});
    if (!inside(e))
      continue;
    const int ex = cellOf(e.x, inv_resolution_), ey = cellOf(e.y, inv_resolution_);
    reach(ox, oy);
    reach(ex, ey);
    traceLine(ox, oy, ex, ey, [&](int x, int y, int, int) {
      const int c = cell(x, y);  // first: it may move `cur` to the next tile
      count(&cur->visits[c], sign);
      return true;
    });
  }
}

uint16_t RenderGrid::hits(int cx, int cy) const {
  const RenderTile* t = tile(cx, cy);
  return t ? t->hits[OccupancyGrid::cellOffset(cx, cy)] : 0;
}

uint16_t RenderGrid::visits(int cx, int cy) const {
  const RenderTile* t = tile(cx, cy);
  return t ? t->visits[OccupancyGrid::cellOffset(cx, cy)] : 0;
}

int8_t RenderGrid::occupancy(int cx, int cy) const {
  const RenderTile* t = tile(cx, cy);
  if (!t)
    return -1;
  const int c = OccupancyGrid::cellOffset(cx, cy);
  const uint16_t v = t->visits[c], n = t->hits[c];
  if (v == 0)
    return -1;
  bool occupied = static_cast<double>(n) / v >= options_.occupied_threshold;
  if (occupied && options_.peak_fraction > 0.0) {
    // Range noise spreads a wall's hits: keep the cells near the local peak.
    const int r = std::max(0, options_.peak_radius);
    uint16_t peak = 0;
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        peak = std::max(peak, hits(cx + dx, cy + dy));
    occupied = n >= options_.peak_fraction * peak;
  }
  return occupied ? 100 : 0;
}

void RenderGrid::row(int y, int x0, int n, int8_t* out) const {
  for (int i = 0; i < n; ++i)
    out[i] = occupancy(x0 + i, y);
}

bool RenderGrid::bounds(int* x0, int* y0, int* x1, int* y1) const {
  if (reach_stale_) {
    reach_stale_ = false;
    reach_x0_ = reach_y0_ = 0;
    reach_x1_ = reach_y1_ = -1;
    bool any = false;
    tiles_.forEach([&](int tx, int ty, const std::unique_ptr<RenderTile>& t) {
      for (int c = 0; c < kTileCells; ++c) {
        if (t->visits[c] == 0)
          continue;
        const int x = (tx << kTileBits) | (c & kTileMask), y = (ty << kTileBits) | (c >> kTileBits);
        if (!any) {
          reach_x0_ = reach_x1_ = x;
          reach_y0_ = reach_y1_ = y;
          any = true;
        }
        reach_x0_ = std::min(reach_x0_, x);
        reach_y0_ = std::min(reach_y0_, y);
        reach_x1_ = std::max(reach_x1_, x);
        reach_y1_ = std::max(reach_y1_, y);
      }
    });
  }
  if (reach_x1_ < reach_x0_)
    return false;
  *x0 = reach_x0_;
  *y0 = reach_y0_;
  *x1 = reach_x1_;
  *y1 = reach_y1_;
  return true;
}

bool RenderGrid::reachedBox(int* x0, int* y0, int* x1, int* y1) const {
  if (reach_x1_ < reach_x0_)
    return false;
  *x0 = reach_x0_;
  *y0 = reach_y0_;
  *x1 = reach_x1_;
  *y1 = reach_y1_;
  return true;
}

std::vector<std::pair<int, int>> RenderGrid::takeChanged() {
  for (const auto& t : changed_list_)
    changed_.slot(t.first, t.second) = 0;
  std::vector<std::pair<int, int>> out;
  out.swap(changed_list_);
  return out;
}

size_t RenderGrid::tileCount() const {
  size_t n = 0;
  tiles_.forEach([&](int, int, const std::unique_ptr<RenderTile>&) { ++n; });
  return n;
}

size_t RenderGrid::bytes() const {
  return tileCount() * sizeof(RenderTile) + tiles_.slots() * sizeof(void*) + changed_.slots();
}

void RenderGrid::clear() {
  reach_x0_ = reach_y0_ = 0;
  reach_x1_ = reach_y1_ = -1;
  reach_stale_ = false;
  tiles_.clear();
  changed_.clear();
  changed_list_.clear();
}

OccupancyRows occupancyRows(const RenderGrid& grid) {
  OccupancyRows rows;
  rows.resolution = grid.resolution();
  int x0, y0, x1, y1;
  if (!grid.bounds(&x0, &y0, &x1, &y1)) {
    rows.width = rows.height = 1;
    rows.row = [](int, int8_t* out) { out[0] = -1; };
    return rows;
  }
  const int margin = grid.options().margin;
  x0 -= margin;
  y0 -= margin;
  x1 += margin;
  y1 += margin;
  rows.width = x1 - x0 + 1;
  rows.height = y1 - y0 + 1;
  rows.origin_x = x0 * rows.resolution;
  rows.origin_y = y0 * rows.resolution;
  const int width = rows.width;
  rows.row = [&grid, x0, y0, width](int y, int8_t* out) { grid.row(y + y0, x0, width, out); };
  return rows;
}

DenseMap denseOccupancy(const RenderGrid& grid) {
  const OccupancyRows rows = occupancyRows(grid);
  DenseMap m;
  m.resolution = rows.resolution;
  m.width = rows.width;
  m.height = rows.height;
  m.origin_x = rows.origin_x;
  m.origin_y = rows.origin_y;
  m.occupancy.resize(static_cast<size_t>(m.width) * m.height);
  m.observed.resize(m.occupancy.size());
  for (int y = 0; y < m.height; ++y) {
    int8_t* row = &m.occupancy[static_cast<size_t>(y) * m.width];
    rows.row(y, row);
    for (int x = 0; x < m.width; ++x)
      m.observed[static_cast<size_t>(y) * m.width + x] = row[x] >= 0;
  }
  return m;
}

}  // namespace minor
