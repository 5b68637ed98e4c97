#include <gtest/gtest.h>

#include "minor/map_export.h"
#include "minor/occupancy_grid.h"

using minor::kCellUnknown;
using minor::OccupancyGrid;

TEST(OccupancyGrid, StartsUnknownAndUnobserved) {
  OccupancyGrid g(0.05);
  EXPECT_EQ(g.value(0, 0), kCellUnknown);
  EXPECT_EQ(g.value(-100000, 77777), kCellUnknown);
  EXPECT_FALSE(g.observed(3, 3));
  EXPECT_EQ(g.tileCount(), 0u);
}

TEST(OccupancyGrid, CellIndexIsAFloor) {
  OccupancyGrid g(0.05);
  EXPECT_EQ(g.cellIndex(0.0), 0);
  EXPECT_EQ(g.cellIndex(0.049), 0);
  EXPECT_EQ(g.cellIndex(0.051), 1);
  EXPECT_EQ(g.cellIndex(-0.001), -1);
  EXPECT_EQ(g.cellIndex(-0.051), -2);
  EXPECT_EQ(g.cellIndex(-120.0), -2400);
}

TEST(OccupancyGrid, GrowthKeepsCellsAtTheirWorldCoordinates) {
  OccupancyGrid g(0.05);
  *g.mutableCell(2, 3) = 111;
  *g.mutableCell(-1, -1) = 222;
  // Grow far in every direction.
  *g.mutableCell(5000, 7) = 333;
  *g.mutableCell(-4000, -3000) = 444;
  *g.mutableCell(10, 6000) = 555;
  EXPECT_EQ(g.value(2, 3), 111);
  EXPECT_EQ(g.value(-1, -1), 222);
  EXPECT_EQ(g.value(5000, 7), 333);
  EXPECT_EQ(g.value(-4000, -3000), 444);
  EXPECT_EQ(g.value(10, 6000), 555);
  EXPECT_TRUE(g.observed(2, 3));
  EXPECT_FALSE(g.observed(2, 4));
  EXPECT_EQ(g.value(2, 4), kCellUnknown);
  // Only touched tiles are allocated, however large the box.
  EXPECT_EQ(g.tileCount(), 5u);
}

TEST(OccupancyGrid, CopyOnWrite) {
  OccupancyGrid a(0.05);
  for (int x = 0; x < 200; ++x)
    *a.mutableCell(x, 0) = 1000;  // 4 tiles
  OccupancyGrid b = a;
  EXPECT_EQ(a.sharedTileCount(), 4u);
  EXPECT_TRUE(b.sharesTileWith(a, 10, 0));
  *b.mutableCell(10, 0) = 7;
  EXPECT_EQ(a.value(10, 0), 1000);  // the original is untouched
  EXPECT_EQ(b.value(10, 0), 7);
  EXPECT_FALSE(b.sharesTileWith(a, 10, 0));
  EXPECT_TRUE(b.sharesTileWith(a, 150, 0));  // untouched tiles stay shared
  EXPECT_EQ(a.sharedTileCount(), 3u);
  // A tile only one grid holds is written in place.
  const minor::Tile* before = b.tile(10, 0);
  *b.mutableCell(11, 0) = 8;
  EXPECT_EQ(b.tile(10, 0), before);
}

TEST(OccupancyGrid, ObservedAreaCountsWrittenCellsOnly) {
  OccupancyGrid g(0.05);
  EXPECT_EQ(g.observedCellCount(), 0u);
  EXPECT_DOUBLE_EQ(g.observedArea(), 0.0);
  // A 40 x 30 block across tile borders and the origin, one cell written twice,
  // and one far cell: allocated-but-unwritten cells of those tiles do not count.
  for (int x = -20; x < 20; ++x)
    for (int y = -10; y < 20; ++y)
      *g.mutableCell(x, y) = 60000;
  *g.mutableCell(0, 0) = 100;
  *g.mutableCell(5000, -7000) = 0;
  EXPECT_EQ(g.observedCellCount(), 40u * 30u + 1u);
  EXPECT_NEAR(g.observedArea(), (40 * 30 + 1) * 0.05 * 0.05, 1e-9);
  // A copy sees the same area; writing a new cell in it changes only the copy's.
  OccupancyGrid c = g;
  *c.mutableCell(100, 100) = 5;
  EXPECT_EQ(c.observedCellCount(), g.observedCellCount() + 1);
  // Reading does not observe.
  EXPECT_EQ(g.value(300, 300), kCellUnknown);
  EXPECT_EQ(g.observedCellCount(), 40u * 30u + 1u);
  g.clear();
  EXPECT_EQ(g.observedCellCount(), 0u);
}
