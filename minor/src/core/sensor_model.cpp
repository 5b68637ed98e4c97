#include "minor/sensor_model.h"

#include <cmath>

namespace minor {

namespace {

// Interpolation runs in fixed point: a point's position in cells carries
// kFracBits of fraction, and the bilinear blend stays in integers (int -> double
// conversions would chain the loop through false register dependencies).
constexpr int kFracBits = 10;
constexpr int64_t kOne = 1 << kFracBits;
constexpr double kScale = static_cast<double>(kOne);
// Keeps the truncation of a positive number, i.e. a floor.
constexpr int64_t kFloorOffset = int64_t{1} << (24 + kFracBits);

inline int64_t bilinear(int64_t v00, int64_t v10, int64_t v01, int64_t v11, int64_t fx,
                        int64_t fy) {
  const int64_t a = v00 * (kOne - fx) + v10 * fx, b = v01 * (kOne - fx) + v11 * fx;
  return a * (kOne - fy) + b * fy;  // value * 2^(2 kFracBits)
}

// Bilinear interpolation between the four cell centres around a point, so that
// the fit varies smoothly below one cell and the climb can settle inside a cell.
// gx, gy: cell units from cell centres, times 2^kFracBits.
inline int64_t interpolated(const OccupancyGrid& grid, int64_t gx, int64_t gy) {
  const int ix = static_cast<int>(gx >> kFracBits), iy = static_cast<int>(gy >> kFracBits);
  const int64_t fx = gx & (kOne - 1), fy = gy & (kOne - 1);
  const Tile* t = grid.tile(ix, iy);
  if (t && (ix & kTileMask) != kTileMask && (iy & kTileMask) != kTileMask) {
    const uint16_t* c = &t->cells[OccupancyGrid::cellOffset(ix, iy)];  // all four in one tile
    return bilinear(c[0], c[1], c[kTileSize], c[kTileSize + 1], fx, fy);
  }
  return bilinear(grid.value(ix, iy), grid.value(ix + 1, iy), grid.value(ix, iy + 1),
                  grid.value(ix + 1, iy + 1), fx, fy);
}

// The same over the coarse level's block centres.
inline int64_t interpolatedCoarse(const OccupancyGrid& grid, int64_t gx, int64_t gy) {
  const int ix = static_cast<int>(gx >> kFracBits), iy = static_cast<int>(gy >> kFracBits);
  const int64_t fx = gx & (kOne - 1), fy = gy & (kOne - 1);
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
  if (points.empty())
    return fit;
  const double inv = grid.inverseResolution() / (kCoarse ? kCoarseFactor : 1) * kScale;
  // Fixed-point cell units measured from cell (or block) centres, offset positive.
  const double c = std::cos(pose.theta) * inv, s = std::sin(pose.theta) * inv;
  const double off = static_cast<double>(kFloorOffset) - 0.5 * kScale;
  const double tx = pose.x * inv + off, ty = pose.y * inv + off;
  // Two passes over blocks of points: first all positions (arithmetic only),
  // then all lookups, which no longer wait on each other's arithmetic.
  constexpr int kBlock = 64;
  int64_t gx[kBlock], gy[kBlock];
  int64_t sum = 0;
  int n = 0;
  const size_t step = static_cast<size_t>(stride);
  size_t i = 0;
  while (i < points.size()) {
    int m = 0;
    for (; m < kBlock && i < points.size(); ++m, i += step) {
      const Point2D& p = points[i];
      gx[m] = static_cast<int64_t>(c * p.x - s * p.y + tx) - kFloorOffset;
      gy[m] = static_cast<int64_t>(s * p.x + c * p.y + ty) - kFloorOffset;
    }
    int64_t part0 = 0, part1 = 0;  // two chains of additions instead of one
    int k = 0;
    for (; k + 1 < m; k += 2) {
      part0 += kCoarse ? interpolatedCoarse(grid, gx[k], gy[k]) : interpolated(grid, gx[k], gy[k]);
      part1 += kCoarse ? interpolatedCoarse(grid, gx[k + 1], gy[k + 1])
                       : interpolated(grid, gx[k + 1], gy[k + 1]);
    }
    if (k < m)
      part0 += kCoarse ? interpolatedCoarse(grid, gx[k], gy[k]) : interpolated(grid, gx[k], gy[k]);
    sum += part0 + part1;
    n += m;
  }
  fit.points = n;
  // The mean value times 1024.
  fit.value = sum / (int64_t{n} << (2 * kFracBits - 10));
  return fit;
}

}  // namespace

ScanFit scoreScan(const OccupancyGrid& grid, const std::vector<Point2D>& points,
                  const Pose2D& pose) {
  return score<false>(grid, points, pose, 1);
}

double interpolatedValue(const OccupancyGrid& grid, double x, double y) {
  const double inv = grid.inverseResolution() * kScale;
  const double off = static_cast<double>(kFloorOffset) - 0.5 * kScale;
  const int64_t gx = static_cast<int64_t>(x * inv + off) - kFloorOffset;
  const int64_t gy = static_cast<int64_t>(y * inv + off) - kFloorOffset;
  return static_cast<double>(interpolated(grid, gx, gy)) /
         (static_cast<double>(kOne * kOne) * kCellFree);
}

ScanFit scoreScanCoarse(const OccupancyGrid& grid, const std::vector<Point2D>& points,
                        const Pose2D& pose, int stride) {
  return score<true>(grid, points, pose, stride < 1 ? 1 : stride);
}

}  // namespace minor
