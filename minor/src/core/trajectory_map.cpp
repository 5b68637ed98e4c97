#include "minor/trajectory_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "minor/bresenham.h"
#include "minor/map_update.h"
#include "minor/occupancy_grid.h"

namespace minor {

CompactScan compactScan(const ScanPoints& points) {
  CompactScan c;
  c.origin_x = static_cast<float>(points.origin.x);
  c.origin_y = static_cast<float>(points.origin.y);
  c.hits.reserve(points.hits.size() * 2);
  for (const Point2D& p : points.hits) {
    c.hits.push_back(static_cast<float>(p.x));
    c.hits.push_back(static_cast<float>(p.y));
  }
  c.clears.reserve(points.clear_ends.size() * 2);
  for (const Point2D& p : points.clear_ends) {
    c.clears.push_back(static_cast<float>(p.x));
    c.clears.push_back(static_cast<float>(p.y));
  }
  return c;
}

namespace {

inline int cellOf(double v, double inv) {
  return static_cast<int>(std::floor(v * inv));
}

// As updateMap does: what lies beyond the mappable area (or is NaN) is left out,
// so that one wild pose or beam cannot size the map.
inline bool inside(const Point2D& p) {
  return std::abs(p.x) <= kMaxMapRadius && std::abs(p.y) <= kMaxMapRadius;
}

}  // namespace

DenseMap renderMap(const std::vector<PosedScan>& scans, double resolution,
                   const RenderOptions& options) {
  DenseMap m;
  m.resolution = resolution;
  const double inv = 1.0 / resolution;
  int x0 = std::numeric_limits<int>::max(), y0 = x0;
  int x1 = std::numeric_limits<int>::min(), y1 = x1;
  auto grow = [&](const Point2D& p) {
    const int cx = cellOf(p.x, inv), cy = cellOf(p.y, inv);
    x0 = std::min(x0, cx);
    y0 = std::min(y0, cy);
    x1 = std::max(x1, cx);
    y1 = std::max(y1, cy);
  };
  for (const PosedScan& s : scans) {
    const Point2D o = s.scan ? s.pose.transform({s.scan->origin_x, s.scan->origin_y}) : Point2D();
    if (!s.scan || !inside(o))
      continue;
    grow(o);
    for (const auto* v : {&s.scan->hits, &s.scan->clears})
      for (size_t i = 0; i + 1 < v->size(); i += 2) {
        const Point2D p = s.pose.transform({(*v)[i], (*v)[i + 1]});
        if (inside(p))
          grow(p);
      }
  }
  if (x0 > x1) {
    m.width = m.height = 1;
    m.occupancy.assign(1, -1);
    m.raw.assign(1, kCellUnknown);
    m.observed.assign(1, 0);
    return m;
  }
  x0 -= options.margin;
  y0 -= options.margin;
  x1 += options.margin;
  y1 += options.margin;
  m.width = x1 - x0 + 1;
  m.height = y1 - y0 + 1;
  m.origin_x = x0 * resolution;
  m.origin_y = y0 * resolution;
  const size_t n = static_cast<size_t>(m.width) * m.height;
  // 16-bit counts, saturating, keep a large map's working set small.
  std::vector<uint16_t> hits(n, 0), visits(n, 0);
  auto bump = [](uint16_t& c) {
    if (c != 0xFFFF)
      ++c;
  };
  auto at = [&](int cx, int cy) { return static_cast<size_t>(cy - y0) * m.width + (cx - x0); };

  for (const PosedScan& s : scans) {
    if (!s.scan)
      continue;
    const Point2D o = s.pose.transform({s.scan->origin_x, s.scan->origin_y});
    if (!inside(o))
      continue;
    const int ox = cellOf(o.x, inv), oy = cellOf(o.y, inv);
    const std::vector<float>& h = s.scan->hits;
    for (size_t i = 0; i + 1 < h.size(); i += 2) {
      const Point2D e = s.pose.transform({h[i], h[i + 1]});
      if (!inside(e))
        continue;
      const int ex = cellOf(e.x, inv), ey = cellOf(e.y, inv);
      traceLine(ox, oy, ex, ey, [&](int x, int y, int k, int last) {
        const size_t c = at(x, y);
        bump(visits[c]);
        if (k == last)
          bump(hits[c]);
        return true;
      });
    }
    const std::vector<float>& f = s.scan->clears;
    for (size_t i = 0; i + 1 < f.size(); i += 2) {
      const Point2D e = s.pose.transform({f[i], f[i + 1]});
      if (!inside(e))
        continue;
      traceLine(ox, oy, cellOf(e.x, inv), cellOf(e.y, inv), [&](int x, int y, int, int) {
        bump(visits[at(x, y)]);
        return true;
      });
    }
  }

  m.occupancy.assign(n, -1);
  m.observed.assign(n, 0);
  const int r = std::max(0, options.peak_radius);
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x) {
      const size_t i = static_cast<size_t>(y) * m.width + x;
      if (visits[i] == 0)
        continue;
      const double p = static_cast<double>(hits[i]) / visits[i];
      m.observed[i] = 1;
      bool occupied = p >= options.occupied_threshold;
      if (occupied && options.peak_fraction > 0.0) {
        uint16_t peak = 0;
        for (int dy = -r; dy <= r; ++dy)
          for (int dx = -r; dx <= r; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if (nx >= 0 && ny >= 0 && nx < m.width && ny < m.height)
              peak = std::max(peak, hits[static_cast<size_t>(ny) * m.width + nx]);
          }
        occupied = hits[i] >= options.peak_fraction * peak;
      }
      m.occupancy[i] = occupied ? 100 : 0;
    }
  return m;
}

}  // namespace minor
