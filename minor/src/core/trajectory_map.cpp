#include "minor/trajectory_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "minor/render_grid.h"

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

DenseMap renderMap(const std::vector<PosedScan>& scans, double resolution,
                   const RenderOptions& options) {
  RenderGrid grid(resolution, options);
  for (const PosedScan& s : scans)
    if (s.scan)
      grid.add(s.pose, *s.scan);
  return denseOccupancy(grid);
}

}  // namespace minor
