#include <gtest/gtest.h>

#include <cmath>

#include "minor/laser_scan.h"
#include "minor/map_update.h"
#include "minor/occupancy_grid.h"

using namespace minor;

namespace {

ScanPoints singleBeam(double range) {
  ScanPoints p;
  p.origin = {0.0, 0.0};
  p.hits.push_back({range, 0.0});
  p.match = p.hits;
  return p;
}

}  // namespace

TEST(MapUpdate, HitTurnsOccupiedRayFreeAndBeyondStaysUnknown) {
  OccupancyGrid g(0.05);
  MapUpdateOptions opt;
  // Cell centres: the robot at the middle of cell (0, 0), the hit in cell (40, 0).
  const Pose2D pose(0.025, 0.025, 0.0);
  for (int i = 0; i < 30; ++i)
    updateMap(singleBeam(2.0), pose, opt, &g);
  const int hit = g.cellIndex(2.025);
  EXPECT_LT(g.value(hit, 0), 6000) << "hit cell must be near occupied";
  for (int x = 0; x < hit - 2; ++x)
    EXPECT_GT(g.value(x, 0), 60000) << "ray cell " << x;
  // Behind the hit: never lighter than unknown, far cells untouched.
  for (int x = hit + 1; x < hit + 10; ++x)
    EXPECT_LE(g.value(x, 0), kCellUnknown) << x;
  EXPECT_FALSE(g.observed(hit + 5, 0));
  EXPECT_EQ(g.value(hit + 20, 0), kCellUnknown);
  // Cells off the beam are untouched.
  EXPECT_FALSE(g.observed(10, 3));
}

TEST(MapUpdate, BlendFollowsTheQuality) {
  OccupancyGrid g(0.05);
  MapUpdateOptions opt;
  opt.quality = 0.25;
  updateMap(singleBeam(1.0), Pose2D(0.025, 0.025, 0.0), opt, &g);
  // One update moves a free ray cell a quarter of the way from the midpoint.
  EXPECT_NEAR(g.value(5, 0), kCellUnknown + 0.25 * (kCellFree - kCellUnknown), 2.0);
  // The hit's cell was new: it took its value at once.
  const int hit = g.cellIndex(1.025);
  const uint16_t first = g.value(hit, 0);
  EXPECT_LT(first, 2000);
  // Seen again as free space, it moves a quarter of the way.
  updateMap(singleBeam(2.0), Pose2D(0.025, 0.025, 0.0), opt, &g);
  EXPECT_NEAR(g.value(hit, 0), 0.75 * first + 0.25 * kCellFree, 300.0);
}

// A wall seen once is as dark as one seen many times: blended up from unknown,
// the part of a wall just come into view was fainter than the part seen for
// long, and a scan fitted better pulled back onto the old part.
TEST(MapUpdate, AWallFirstSeenIsAsDarkAsAWallSeenLong) {
  OccupancyGrid once(0.05), often(0.05);
  MapUpdateOptions opt;
  updateMap(singleBeam(2.0), Pose2D(0.025, 0.025, 0.0), opt, &once);
  for (int i = 0; i < 40; ++i)
    updateMap(singleBeam(2.0), Pose2D(0.025, 0.025, 0.0), opt, &often);
  const int hit = once.cellIndex(2.025);
  for (int x = hit - 2; x <= hit + 1; ++x)
    EXPECT_NEAR(once.value(x, 0), often.value(x, 0), 600.0)
        << "cell " << x - hit << " from the hit";
}

// A wall seen at a grazing angle is as dark as one seen head-on: measured along
// the beam, the hole of a grazing beam left the wall's cells beside each hit
// faint, so walls were darkest where the robot had passed them square on.
TEST(MapUpdate, AWallSeenAtAGrazingAngleIsAsDarkAsOneSeenHeadOn) {
  // A wall along y = 1.025 (the centre row of cells 20), beams every 0.5 degrees
  // from 12 to 168 degrees: head-on above the robot, 14 degrees at x = 4.
  OccupancyGrid g(0.05);
  MapUpdateOptions opt;
  ScanPoints p;
  for (double a = 12.0; a <= 168.0; a += 0.5) {
    const double t = a * kPi / 180.0;
    p.hits.push_back({1.0 * std::cos(t) / std::sin(t), 1.0});
  }
  p.match = p.hits;
  for (int i = 0; i < 20; ++i)
    updateMap(p, Pose2D(0.025, 0.025, 0.0), opt, &g);
  const int row = g.cellIndex(1.025);
  double head_on = 0.0, grazing = 0.0;
  int n_head = 0, n_graze = 0;
  for (int x = g.cellIndex(-0.5); x <= g.cellIndex(0.5); ++x, ++n_head)
    head_on += g.value(x, row);
  for (int x = g.cellIndex(3.5); x <= g.cellIndex(4.5); ++x, ++n_graze)
    grazing += g.value(x, row);
  head_on /= n_head;
  grazing /= n_graze;
  EXPECT_LT(head_on, 3000.0);
  EXPECT_LT(grazing, head_on + 3000.0) << "head-on " << head_on << ", grazing " << grazing;
  // The row in front of the wall is free in both places, and alike.
  const int front = row - 2;
  EXPECT_GT(g.value(g.cellIndex(0.0), front), 40000);
  EXPECT_GT(g.value(g.cellIndex(4.0), front), 20000);
}

TEST(MapUpdate, NoReturnBeamsClearWeaklyUpToTheirLength) {
  OccupancyGrid g(0.05);
  MapUpdateOptions opt;
  ScanPoints p;
  p.clear_ends.push_back({1.0, 0.0});
  updateMap(p, Pose2D(0.025, 0.025, 0.0), opt, &g);
  EXPECT_GT(g.value(10, 0), kCellUnknown);
  EXPECT_LT(g.value(10, 0), kCellUnknown + 0.1 * (kCellFree - kCellUnknown));
  EXPECT_FALSE(g.observed(25, 0));
}

TEST(MapUpdate, ObstacleSeenFromBehindTheWallIsNotErased) {
  // A wall at x = 2 seen from the left; a second robot on the right sees the same wall.
  OccupancyGrid g(0.05);
  MapUpdateOptions opt;
  for (int i = 0; i < 20; ++i)
    updateMap(singleBeam(2.0), Pose2D(0.025, 0.025, 0.0), opt, &g);
  const int wall = g.cellIndex(2.025);
  const uint16_t before = g.value(wall, 0);
  ScanPoints from_right;
  from_right.hits.push_back({1.0, 0.0});
  for (int i = 0; i < 20; ++i)
    updateMap(from_right, Pose2D(3.025, 0.025, kPi), opt, &g);
  EXPECT_LE(g.value(wall, 0), before + 200);
  EXPECT_LT(g.value(wall, 0), 8000);
}

TEST(MapUpdate, BeamsOutsideTheMappableAreaAreLeftOut) {
  OccupancyGrid g(0.05);
  ScanPoints p;
  p.hits.push_back({1.0, 0.0});
  p.hits.push_back({1e7, 0.0});
  p.hits.push_back({std::nan(""), 0.0});
  updateMap(p, Pose2D(0.025, 0.025, 0.0), MapUpdateOptions(), &g);
  EXPECT_TRUE(g.observed(g.cellIndex(1.025), 0));
  int x0, y0, x1, y1;
  ASSERT_TRUE(g.bounds(&x0, &y0, &x1, &y1));
  EXPECT_LT(x1 - x0, 1000);
  // A pose that is not a number maps nothing at all.
  OccupancyGrid h(0.05);
  updateMap(p, Pose2D(std::nan(""), 0.0, 0.0), MapUpdateOptions(), &h);
  EXPECT_EQ(h.tileCount(), 0u);
}
