#include "minor/submap_builder.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace minor {

namespace {

// The spread of a submap's likelihood field around each hit.
constexpr double kFieldSigma = 0.075;  // m

// The rays of the scans, near hits only: far ones are noisy, and a submap must
// stay small.
void castNearHits(const std::vector<PosedScan>& scans, double max_range, RenderGrid* reach) {
  const Pose2D anchor = scans.front().pose;
  for (const PosedScan& s : scans) {
    if (!s.scan)
      continue;
    CompactScan near;
    near.origin_x = s.scan->origin_x;
    near.origin_y = s.scan->origin_y;
    for (const Point2D& p : scanPointsWithin(*s.scan, max_range, 0.0)) {
      near.hits.push_back(static_cast<float>(p.x));
      near.hits.push_back(static_cast<float>(p.y));
    }
    reach->add(anchor.between(s.pose), near);
  }
}

// A likelihood field of the hits (Thrun's end-point model): how close each cell
// is to a cell where beams ended, as a Gaussian of that distance. The submap's
// scans are few and a far wall is hit sparsely: the field gives the search a
// smooth, wide enough target where a grid of hits would be a sieve.
void fillLikelihoodField(const RenderGrid& reach, double resolution, OccupancyGrid* field) {
  const int radius = static_cast<int>(std::ceil(3.0 * kFieldSigma / resolution));
  const double inv2s2 = resolution * resolution / (2.0 * kFieldSigma * kFieldSigma);
  std::vector<uint16_t> profile;
  for (int d2 = 0; d2 <= 2 * radius * radius; ++d2)
    profile.push_back(static_cast<uint16_t>(
        std::lround(static_cast<double>(kCellUnknown) * (1.0 - std::exp(-d2 * inv2s2)))));
  OccupancyGrid::WriteCursor cursor;  // a hit's disk lies mostly in one tile
  reach.forEachTile([&](int tx, int ty) {
    for (int c = 0; c < kTileCells; ++c) {
      const int cx = (tx << kTileBits) | (c & kTileMask), cy = (ty << kTileBits) | (c >> kTileBits);
      if (reach.hits(cx, cy) == 0)
        continue;
      for (int dy = -radius; dy <= radius; ++dy)
        for (int dx = -radius; dx <= radius; ++dx) {
          const int d2 = dx * dx + dy * dy;
          if (d2 > radius * radius)
            continue;
          uint16_t* v = field->mutableCell(cx + dx, cy + dy, &cursor);
          *v = std::min(*v, profile[static_cast<size_t>(d2)]);
        }
    }
  });
}

}  // namespace

Submap buildSubmap(const std::vector<PosedScan>& scans, double max_range, double resolution) {
  Submap sub{OccupancyGrid(resolution), RenderGrid(resolution, RenderOptions())};
  if (scans.empty())
    return sub;
  castNearHits(scans, max_range, &sub.reach);
  fillLikelihoodField(sub.reach, resolution, &sub.field);
  return sub;
}

std::vector<Point2D> scanPointsWithin(const CompactScan& scan, double max_range, double spacing) {
  std::vector<Point2D> out;
  const double r2 = max_range * max_range, s2 = spacing * spacing;
  for (size_t i = 0; i + 1 < scan.hits.size(); i += 2) {
    const Point2D p{scan.hits[i], scan.hits[i + 1]};
    const double dx = p.x - scan.origin_x, dy = p.y - scan.origin_y;
    if (dx * dx + dy * dy > r2)
      continue;
    if (!out.empty()) {
      const double ex = p.x - out.back().x, ey = p.y - out.back().y;
      if (ex * ex + ey * ey < s2)
        continue;
    }
    out.push_back(p);
  }
  return out;
}

ScanPoints toScanPoints(const CompactScan& scan) {
  ScanPoints p;
  p.origin = {scan.origin_x, scan.origin_y};
  for (size_t i = 0; i + 1 < scan.hits.size(); i += 2)
    p.hits.push_back({scan.hits[i], scan.hits[i + 1]});
  for (size_t i = 0; i + 1 < scan.clears.size(); i += 2)
    p.clear_ends.push_back({scan.clears[i], scan.clears[i + 1]});
  return p;
}

}  // namespace minor
