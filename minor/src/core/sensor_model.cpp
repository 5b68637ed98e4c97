#include "minor/sensor_model.h"

#include <cmath>

namespace minor {

namespace {

// Floor of a cell-unit coordinate (the offset keeps the truncation positive).
inline int floorIndex(double g) { return static_cast<int>(g + (1 << 24)) - (1 << 24); }

inline double bilinear(double v00, double v10, double v01, double v11, double fx, double fy) {
  const double a = v00 + (v10 - v00) * fx, b = v01 + (v11 - v01) * fx;
  return a + (b - a) * fy;
}

// Bilinear interpolation between the four cell centres around a point, so that
// the fit varies smoothly below one cell and the climb can settle inside a cell.
inline double interpolated(const OccupancyGrid& grid, double gx, double gy) {
  const int ix = floorIndex(gx), iy = floorIndex(gy);
  const double fx = gx - ix, fy = gy - iy;
  const Tile* t = grid.tile(ix, iy);
  if (t && (ix & kTileMask) != kTileMask && (iy & kTileMask) != kTileMask) {
    const uint16_t* c = &t->cells[OccupancyGrid::cellOffset(ix, iy)];  // all four in one tile
    return bilinear(c[0], c[1], c[kTileSize], c[kTileSize + 1], fx, fy);
  }
  return bilinear(grid.value(ix, iy), grid.value(ix + 1, iy), grid.value(ix, iy + 1),
                  grid.value(ix + 1, iy + 1), fx, fy);
}

// The same over the coarse level's block centres.
inline double interpolatedCoarse(const OccupancyGrid& grid, double gx, double gy) {
  const int ix = floorIndex(gx), iy = floorIndex(gy);
  const double fx = gx - ix, fy = gy - iy;
  const Tile* t = grid.tile(ix << kCoarseBits, iy << kCoarseBits);
  if (t && (ix & kCoarseTileMask) != kCoarseTileMask && (iy & kCoarseTileMask) != kCoarseTileMask) {
    const uint16_t* c = &t->coarse[OccupancyGrid::coarseOffset(ix, iy)];
    return bilinear(c[0], c[1], c[kCoarseTileSize], c[kCoarseTileSize + 1], fx, fy);
  }
  return bilinear(grid.coarseValue(ix, iy), grid.coarseValue(ix + 1, iy),
                  grid.coarseValue(ix, iy + 1), grid.coarseValue(ix + 1, iy + 1), fx, fy);
}

template <bool kCoarse>
ScanFit score(const OccupancyGrid& grid, const std::vector<Point2D>& points, const Pose2D& pose,
              int stride) {
  ScanFit fit;
  if (points.empty()) return fit;
  const double inv = grid.inverseResolution() / (kCoarse ? kCoarseFactor : 1);
  // Cell-unit coordinates measured from cell (or block) centres.
  const double c = std::cos(pose.theta) * inv, s = std::sin(pose.theta) * inv;
  const double tx = pose.x * inv - 0.5, ty = pose.y * inv - 0.5;
  double sum = 0.0;
  int n = 0;
  for (size_t i = 0; i < points.size(); i += static_cast<size_t>(stride), ++n) {
    const Point2D& p = points[i];
    const double gx = c * p.x - s * p.y + tx, gy = s * p.x + c * p.y + ty;
    sum += kCoarse ? interpolatedCoarse(grid, gx, gy) : interpolated(grid, gx, gy);
  }
  fit.points = n;
  fit.value = static_cast<int64_t>(sum * 1024.0 / n);
  return fit;
}

}  // namespace

ScanFit scoreScan(const OccupancyGrid& grid, const std::vector<Point2D>& points,
                  const Pose2D& pose) {
  return score<false>(grid, points, pose, 1);
}

ScanFit scoreScanCoarse(const OccupancyGrid& grid, const std::vector<Point2D>& points,
                        const Pose2D& pose, int stride) {
  return score<true>(grid, points, pose, stride < 1 ? 1 : stride);
}

}  // namespace minor
