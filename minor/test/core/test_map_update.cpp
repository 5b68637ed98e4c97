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
  EXPECT_NEAR(g.value(g.cellIndex(1.025), 0), kCellUnknown * 0.75, 300.0);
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
