// The matching grid kept in step with a corrected history: a correction after
// a loop rewrites only where scans moved, and gives the grid built from scratch.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "minor/corrected_grid.h"
#include "minor/submap_builder.h"
#include "ring_corridor.h"

using namespace minor;

namespace {

struct RingHistory {
  std::vector<std::shared_ptr<const CompactScan>> scans;
  std::vector<Pose2D> odom;  // the drifting poses the filter first had
  std::vector<Pose2D> corrected;
};

// Most of a lap of a ring corridor (240 m around): the odometry's poses, and a
// loop correction that leaves the first 300 scans where they were and takes the
// later ones, more and more, to the truth.
RingHistory ringHistory() {
  RingCorridor ring;
  ring.side = 60.0;
  ring.range = 20.0;
  const SyntheticWorld world = ringWorld(ring);
  const RingDrive run = driveRing(ring, world, 700, 0.3);
  RingHistory h;
  ScanOptions so;
  so.no_return_clear_range = 2.0;
  for (size_t i = 0; i < run.scans.size(); ++i) {
    ScanPoints pts;
    EXPECT_EQ(convertScan(run.scans[i], LaserMount(), so, &pts), ScanStatus::kOk);
    h.scans.push_back(std::make_shared<const CompactScan>(compactScan(pts)));
    h.odom.push_back(run.odom[i]);
    const double k = i < 300 ? 0.0 : std::min(1.0, (i - 300.0) / 200.0);
    const Pose2D& t = run.truth[i];
    const Pose2D& o = run.odom[i];
    h.corrected.push_back(Pose2D(o.x + k * (t.x - o.x), o.y + k * (t.y - o.y),
                                 o.theta + k * normalizeAngle(t.theta - o.theta)));
  }
  return h;
}

OccupancyGrid fromScratch(const RingHistory& h, const std::vector<Pose2D>& poses, size_t n,
                          const MapUpdateOptions& mo, double res) {
  OccupancyGrid g(res);
  for (size_t i = 0; i < n; ++i)
    updateMap(toScanPoints(*h.scans[i]), poses[i], mo, &g);
  return g;
}

}  // namespace

// Cells of `a` that differ from every cell of `b` within one cell around by more
// than `tolerance`, and cells of `a` that differ from `b` at all.
struct Difference {
  size_t far = 0, unequal = 0, cells = 0;
};
Difference compare(const OccupancyGrid& a, const OccupancyGrid& b, int tolerance) {
  Difference d;
  int x0, y0, x1, y1, u0, v0, u1, v1;
  if (!a.bounds(&x0, &y0, &x1, &y1) || !b.bounds(&u0, &v0, &u1, &v1))
    return d;
  x0 = std::min(x0, u0), y0 = std::min(y0, v0), x1 = std::max(x1, u1), y1 = std::max(y1, v1);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      if (!a.observed(x, y) && !b.observed(x, y))
        continue;
      ++d.cells;
      const int va = a.value(x, y);
      if (va != b.value(x, y))
        ++d.unequal;
      int best = 1 << 20;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          best = std::min(best, std::abs(va - static_cast<int>(b.value(x + dx, y + dy))));
      if (best > tolerance)
        ++d.far;
    }
  return d;
}

// A correction after a loop: the first 500 scans are in the grid at the
// odometry's poses; the correction moves the later ones and 200 more come. The
// grid is then the one built from scratch from the corrected poses, within a
// cell, while only the scans crossing where something moved were written again.
TEST(CorrectedGrid, ACorrectionGivesTheGridBuiltFromScratch) {
  const RingHistory h = ringHistory();
  const double res = 0.05;
  const MapUpdateOptions mo;
  CorrectedGrid g(res, mo);
  std::vector<std::shared_ptr<const CompactScan>> first(h.scans.begin(), h.scans.begin() + 500);
  const CorrectedGrid::Cost c0 =
      g.update(first, std::vector<Pose2D>(h.odom.begin(), h.odom.begin() + 500));
  EXPECT_EQ(c0.added, 500u);
  EXPECT_EQ(c0.moved, 0u);
  // What the filter held: the grid at the old poses, the new scans written on.
  OccupancyGrid stale = g.grid();
  for (size_t i = 500; i < h.scans.size(); ++i)
    updateMap(toScanPoints(*h.scans[i]), h.corrected[i], mo, &stale);

  const CorrectedGrid::Cost c = g.update(h.scans, h.corrected);
  const OccupancyGrid scratch = fromScratch(h, h.corrected, h.scans.size(), mo, res);
  EXPECT_EQ(c.added, 200u);
  EXPECT_GT(c.moved, 150u);
  EXPECT_LT(c.moved, 200u) << "scans that did not move were taken as moved";
  EXPECT_LT(c.replayed, h.scans.size() * 3 / 4) << "the correction rewrote most of the history";
  const Difference d = compare(g.grid(), scratch, 8192);
  const Difference s = compare(stale, scratch, 8192);
  std::printf(
      "corrected: %zu of %zu cells unequal, %zu off by more than 1/8 within a cell; "
      "stale: %zu, %zu; %zu moved, %zu tiles, %zu scans replayed\n",
      d.unequal, d.cells, d.far, s.unequal, s.far, c.moved, c.tiles, c.replayed);
  EXPECT_EQ(d.far, 0u);
  EXPECT_GT(s.far, 1000u) << "the correction moved too little for the test to show anything";
  // Within a cell also in the matcher's eyes: the coarse level agrees too.
  int x0, y0, x1, y1;
  ASSERT_TRUE(scratch.bounds(&x0, &y0, &x1, &y1));
  size_t coarse_far = 0;
  for (int qy = y0 / kCoarseFactor; qy <= y1 / kCoarseFactor; ++qy)
    for (int qx = x0 / kCoarseFactor; qx <= x1 / kCoarseFactor; ++qx) {
      int best = 1 << 20;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          best = std::min(best, std::abs(static_cast<int>(g.grid().coarseValue(qx, qy)) -
                                         static_cast<int>(scratch.coarseValue(qx + dx, qy + dy))));
      coarse_far += best > 8192;
    }
  EXPECT_EQ(coarse_far, 0u);
}

// Nothing moved: nothing is rewritten, and new scans are only added.
TEST(CorrectedGrid, ScansThatDidNotMoveAreNotWrittenAgain) {
  const RingHistory h = ringHistory();
  const MapUpdateOptions mo;
  CorrectedGrid g(0.05, mo);
  std::vector<std::shared_ptr<const CompactScan>> first(h.scans.begin(), h.scans.begin() + 300);
  g.update(first, std::vector<Pose2D>(h.odom.begin(), h.odom.begin() + 300));
  const CorrectedGrid::Cost c = g.update(h.scans, h.odom);
  EXPECT_EQ(c.moved, 0u);
  EXPECT_EQ(c.replayed, 0u);
  EXPECT_EQ(c.added, 400u);
  const Difference d = compare(g.grid(), fromScratch(h, h.odom, h.scans.size(), mo, 0.05), 0);
  EXPECT_EQ(d.unequal, 0u) << "appending scans is not the same as writing them in order";
}
