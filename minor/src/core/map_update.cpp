#include "minor/map_update.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <functional>

#include "minor/bresenham.h"

namespace minor {

namespace {

int blendFactor(double quality) {
  return std::clamp(static_cast<int>(std::lround(quality * 256.0)), 0, 256);
}

inline bool insideMapArea(const Point2D& p) {
  return std::abs(p.x) <= kMaxMapRadius && std::abs(p.y) <= kMaxMapRadius;  // false for NaN
}

inline void blend(uint16_t* cell, int target, int alpha) {
  *cell = static_cast<uint16_t>(((256 - alpha) * static_cast<int>(*cell) + alpha * target) >> 8);
}

// The hole is dug across the surface a beam hits, not along the beam: a beam
// that grazes a wall at angle a crosses the wall's cells over hole / sin(a) of
// its length. Measured along the beam, a wall seen at a grazing angle came out
// faint beside each hit, so walls were darkest where the robot had passed them
// square on, behind it, and a scan fitted best pulled back towards where the
// robot had been: every step was matched short (the along-track bias). Below
// this sine (about 11.5 degrees) the beam is taken as grazing at that angle.
constexpr double kMinIncidenceSine = 0.2;

// The sine of the angle between hit i's beam and the surface through its
// neighbours in the scan; 1 (head-on) where the neighbours are missing or too
// far apart to be the same surface.
double incidenceSine(const ScanPoints& scan, size_t i) {
  if (i == 0 || i + 1 >= scan.hits.size())
    return 1.0;
  const Point2D& h = scan.hits[i];
  const Point2D& a = scan.hits[i - 1];
  const Point2D& b = scan.hits[i + 1];
  const double bx = h.x - scan.origin.x, by = h.y - scan.origin.y;
  const double tx = b.x - a.x, ty = b.y - a.y;
  const double range = std::hypot(bx, by), span = std::hypot(tx, ty);
  if (range <= 0.0 || span <= 1e-9 || span > 0.1 * range + 0.3)
    return 1.0;
  return std::max(std::abs(bx * ty - by * tx) / (range * span), kMinIncidenceSine);
}

// The one traversal of a scan's cells: `cells.take(x, y)` says whether a cell
// is written (and may note it); with Cells::kWrite false nothing is written.
template <typename Cells>
void traverseScan(const ScanPoints& scan, const Pose2D& pose, const MapUpdateOptions& options,
                  OccupancyGrid* grid, Cells& cells) {
  const Point2D o = pose.transform(scan.origin);
  // A pose or beam outside the mappable area (NaN, or kMaxMapRadius away) would
  // make the grid grow without bound: such scans and beams are left out.
  if (!insideMapArea(o))
    return;
  const int ox = grid->cellIndex(o.x), oy = grid->cellIndex(o.y);
  const int alpha = blendFactor(options.quality);
  const int alpha_free = blendFactor(options.no_return_quality);
  const double half_hole = std::max(options.hole_width * 0.5, grid->resolution() * 0.5);

  // Grow once for the whole scan instead of cell by cell.
  int lo_x = ox, lo_y = oy, hi_x = ox, hi_y = oy;
  auto extend = [&](const Point2D& p, double beyond) {
    const double dx = p.x - o.x, dy = p.y - o.y;
    const double d = std::hypot(dx, dy);
    const double k = d > 0.0 ? (d + beyond) / d : 1.0;
    const int cx = grid->cellIndex(o.x + dx * k), cy = grid->cellIndex(o.y + dy * k);
    lo_x = std::min(lo_x, cx);
    lo_y = std::min(lo_y, cy);
    hi_x = std::max(hi_x, cx);
    hi_y = std::max(hi_y, cy);
  };
  struct Hit {
    Point2D at;        // map frame
    double half_hole;  // along the beam
  };
  std::vector<Hit> hits;
  std::vector<Point2D> clears;
  hits.reserve(scan.hits.size());
  clears.reserve(scan.clear_ends.size());
  for (size_t i = 0; i < scan.hits.size(); ++i) {
    const Point2D h = pose.transform(scan.hits[i]);
    if (!insideMapArea(h))
      continue;
    hits.push_back({h, half_hole / incidenceSine(scan, i)});
    extend(h, hits.back().half_hole);
  }
  for (const Point2D& b : scan.clear_ends) {
    const Point2D c = pose.transform(b);
    if (!insideMapArea(c))
      continue;
    clears.push_back(c);
    extend(c, 0.0);
  }
  if (Cells::kWrite)
    grid->reserve(lo_x, lo_y, hi_x, hi_y);

  OccupancyGrid::WriteCursor cursor;
  // Free-space rays of no-return beams first, so that hits drawn after them win.
  for (const Point2D& e : clears) {
    traceLine(ox, oy, grid->cellIndex(e.x), grid->cellIndex(e.y), [&](int x, int y, int, int) {
      if (cells.take(x, y))
        blend(grid->mutableCell(x, y, &cursor), kCellFree, alpha_free);
      return true;
    });
  }

  for (const Hit& hit : hits) {
    const Point2D& h = hit.at;
    const double hole = hit.half_hole;
    const double dx = h.x - o.x, dy = h.y - o.y;
    const double dist = std::hypot(dx, dy);
    if (dist <= 0.0)
      continue;
    const double k = (dist + hole) / dist;
    const int ex = grid->cellIndex(o.x + dx * k), ey = grid->cellIndex(o.y + dy * k);
    const double ux = dx / dist, uy = dy / dist, res = grid->resolution();
    // Measured from cell centres, so the profile does not depend on where in
    // its cell the laser happens to be.
    const double base = -(h.x - 0.5 * res) * ux - (h.y - 0.5 * res) * uy;
    traceLine(ox, oy, ex, ey, [&](int x, int y, int, int) {
      if (!cells.take(x, y))
        return true;
      // Signed distance of this cell from the hit along the beam.
      const double s = (x * res) * ux + (y * res) * uy + base;
      if (s < -hole) {
        blend(grid->mutableCell(x, y, &cursor), kCellFree, alpha);
        return true;
      }
      int target;
      if (s <= 0.0) {
        target = static_cast<int>(kCellFree * (-s / hole));  // 0 at the hit
      } else {
        // Behind the hit the V rises as steeply as in front, so that range noise
        // blurs a wall symmetrically instead of pushing it away from the robot
        // (which inflates the map); but it rises no further than unknown, so
        // nothing behind an obstacle ever turns free.
        target = std::min(static_cast<int>(kCellFree * (s / hole)), static_cast<int>(kCellUnknown));
      }
      // A cell first seen in a hole takes its value at once; later sights blend.
      // Blended up from unknown, a wall just seen was fainter than one seen for
      // long, and a scan fitted better pulled back onto the older part: a pull
      // towards the past, i.e. steps matched short. Free space keeps blending, so
      // that one noisy beam does not clear as much as many.
      const bool first = !grid->observed(x, y);
      blend(grid->mutableCell(x, y, &cursor), target, first ? 256 : alpha);
      return true;
    });
  }
  if (Cells::kWrite)
    grid->refreshCoarse(lo_x, lo_y, hi_x, hi_y);
}

struct AllCells {
  static constexpr bool kWrite = true;
  bool take(int, int) const { return true; }
};

// Calls `inside` once per tile in a row of cells of the same tile.
struct CellsWithin {
  static constexpr bool kWrite = true;
  const std::function<bool(int, int)>& inside;
  int tx = INT_MIN, ty = INT_MIN;
  bool last = false;
  bool take(int x, int y) {
    if ((x >> kTileBits) != tx || (y >> kTileBits) != ty) {
      tx = x >> kTileBits;
      ty = y >> kTileBits;
      last = inside(tx, ty);
    }
    return last;
  }
};

struct TilesCrossed {
  static constexpr bool kWrite = false;
  std::vector<std::pair<int, int>>* tiles;
  bool take(int x, int y) {
    const std::pair<int, int> t(x >> kTileBits, y >> kTileBits);
    if (tiles->empty() || tiles->back() != t)
      tiles->push_back(t);
    return false;
  }
};

}  // namespace

void updateMap(const ScanPoints& scan, const Pose2D& pose, const MapUpdateOptions& options,
               OccupancyGrid* grid) {
  AllCells all;
  traverseScan(scan, pose, options, grid, all);
}

void updateMapWithin(const ScanPoints& scan, const Pose2D& pose, const MapUpdateOptions& options,
                     const std::function<bool(int, int)>& inside, OccupancyGrid* grid) {
  CellsWithin within{inside};
  traverseScan(scan, pose, options, grid, within);
}

std::vector<std::pair<int, int>> scanTiles(const ScanPoints& scan, const Pose2D& pose,
                                           const MapUpdateOptions& options, double resolution) {
  std::vector<std::pair<int, int>> tiles;
  OccupancyGrid geometry(resolution);  // only its cell arithmetic is used
  TilesCrossed crossed{&tiles};
  traverseScan(scan, pose, options, &geometry, crossed);
  std::sort(tiles.begin(), tiles.end());
  tiles.erase(std::unique(tiles.begin(), tiles.end()), tiles.end());
  return tiles;
}

}  // namespace minor
