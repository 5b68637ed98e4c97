// The branch-and-bound window search on synthetic grids.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "match_pattern.h"
#include "minor/branch_and_bound.h"
#include "minor/occupancy_grid.h"

using namespace minor;

// Level h holds the maximum of the 2^h x 2^h cells starting at each cell; free,
// unknown and unseen cells count nothing.
TEST(MatchGrid, LevelsHoldTheMaximumOfTheirBlock) {
  OccupancyGrid g(0.05);
  *g.mutableCell(5, 5) = kCellOccupied;
  *g.mutableCell(9, 9) = kCellFree;
  *g.mutableCell(12, 3) = kCellUnknown;
  const MatchGrid m(g, 4);
  ASSERT_EQ(m.levels(), 4);
  EXPECT_EQ(m.at(0, 5, 5), 255);
  EXPECT_EQ(m.at(0, 9, 9), 0);
  EXPECT_EQ(m.at(0, 12, 3), 0);
  EXPECT_EQ(m.at(0, 6, 5), 0);
  EXPECT_EQ(m.at(0, -100, 500), 0);  // outside the grid
  // The blocks of 4 x 4 cells that hold (5, 5) start at x, y in 2..5.
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x)
      EXPECT_EQ(m.at(2, x, y), (x >= 2 && x <= 5 && y >= 2 && y <= 5) ? 255 : 0) << x << " " << y;
}

// Over a grid of several tiles on both sides of the origin, with cells of every
// shade: each level's every cell, to beyond the grid's edges, is the maximum of
// its block of the base level, and the base level is each cell's darkness.
TEST(MatchGrid, EveryLevelIsTheMaximumOfItsBlockAcrossTiles) {
  OccupancyGrid g(0.05);
  uint64_t state = 12345;
  auto next = [&state]() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<int>(state >> 33);
  };
  for (int k = 0; k < 3000; ++k) {
    const int x = next() % 200 - 90, y = next() % 150 - 70;
    *g.mutableCell(x, y) = static_cast<uint16_t>(next() % (kCellUnknown + 1));
  }
  const int levels = 6;
  const MatchGrid m(g, levels);
  ASSERT_EQ(m.levels(), levels);
  int x0, y0, x1, y1;
  ASSERT_TRUE(g.bounds(&x0, &y0, &x1, &y1));
  for (int y = y0 - 2; y <= y1 + 2; ++y)
    for (int x = x0 - 2; x <= x1 + 2; ++x) {
      const int v = g.observed(x, y) ? (kCellUnknown - g.value(x, y)) / 128 : 0;
      ASSERT_EQ(m.at(0, x, y), std::clamp(v, 0, 255)) << x << " " << y;
    }
  for (int h = 1; h < levels; ++h) {
    const int side = 1 << h;
    for (int y = y0 - side - 1; y <= y1 + 1; y += 3)
      for (int x = x0 - side - 1; x <= x1 + 1; x += 3) {
        int best = 0;
        for (int dy = 0; dy < side; ++dy)
          for (int dx = 0; dx < side; ++dx)
            best = std::max(best, static_cast<int>(m.at(0, x + dx, y + dy)));
        ASSERT_EQ(m.at(h, x, y), best) << h << ": " << x << " " << y;
      }
  }
}

// A scan 0.3 m and 5 degrees from where the window is centred is found where it
// is, to a cell and an angular step.
TEST(BranchAndBound, FindsAKnownOffsetInASyntheticGrid) {
  const std::vector<Point2D> points = matchPattern();
  const Pose2D truth(0.6, -0.4, 0.3);
  OccupancyGrid g(0.05);
  markPattern(points, truth, 0, &g);
  const MatchGrid grid(g, 7);
  WindowSearch w;
  w.centre = truth.compose(Pose2D(0.25, -0.15, 0.08));
  w.xy = 0.5;
  w.theta = 0.15;
  w.min_score = 0.3;
  const WindowMatch m = searchWindow(grid, points, w);
  ASSERT_TRUE(m.found);
  EXPECT_LT(std::hypot(m.pose.x - truth.x, m.pose.y - truth.y), 0.05)
      << m.pose.x << " " << m.pose.y;
  EXPECT_LT(std::abs(normalizeAngle(m.pose.theta - truth.theta)), 0.025) << m.pose.theta;
  EXPECT_GT(m.score, 0.6);
  // The bound skipped most of the window: it holds 21 x 21 cells per step.
  const long window = 21L * 21L * 2L * static_cast<long>(std::ceil(w.theta / 0.02));
  EXPECT_LT(m.evaluated, window);
}

// Nothing scoring less than min_score is returned; just below the best score,
// the same best is.
TEST(BranchAndBound, RespectsMinScore) {
  const std::vector<Point2D> points = matchPattern();
  const Pose2D truth(0.2, 0.1, 0.0);
  OccupancyGrid g(0.05);
  markPattern(points, truth, 0, &g);
  // Half the scan's points see nothing in the grid: the best scores about half.
  std::vector<Point2D> scan = points;
  for (const Point2D& p : points)
    scan.push_back({p.x + 20.0, p.y});
  const MatchGrid grid(g, 7);
  WindowSearch w;
  w.centre = truth;
  w.xy = 0.3;
  w.theta = 0.05;
  w.min_score = 0.1;
  const WindowMatch best = searchWindow(grid, scan, w);
  ASSERT_TRUE(best.found);
  EXPECT_NEAR(best.score, 0.5, 0.02);
  w.min_score = best.score + 0.01;
  EXPECT_FALSE(searchWindow(grid, scan, w).found);
  w.min_score = best.score - 0.01;
  const WindowMatch again = searchWindow(grid, scan, w);
  ASSERT_TRUE(again.found);
  EXPECT_DOUBLE_EQ(again.pose.x, best.pose.x);
  EXPECT_DOUBLE_EQ(again.pose.y, best.pose.y);
  EXPECT_DOUBLE_EQ(again.score, best.score);
}

// With the best pose excluded, the search returns the best outside the zone: the
// pattern's twin 1.5 m away, which fits as well.
TEST(BranchAndBound, AnExcludedZoneYieldsTheBestOutsideIt) {
  const std::vector<Point2D> points = matchPattern();
  const Pose2D a(0.0, 0.0, 0.0), b(1.5, 0.0, 0.0);
  OccupancyGrid g(0.05);
  markPattern(points, a, 0, &g);
  markPattern(points, b, 0, &g);
  const MatchGrid grid(g, 7);
  WindowSearch w;
  w.centre = Pose2D(0.75, 0.0, 0.0);
  w.xy = 1.0;
  w.theta = 0.05;
  w.min_score = 0.5;
  const WindowMatch first = searchWindow(grid, points, w);
  ASSERT_TRUE(first.found);
  EXPECT_DOUBLE_EQ(first.score, 1.0);
  const Pose2D& twin = std::abs(first.pose.x - a.x) < 0.01 ? b : a;
  ASSERT_LT(std::min(std::abs(first.pose.x - a.x), std::abs(first.pose.x - b.x)), 0.01);
  WindowSearch second = w;
  second.exclude = first.pose;
  second.exclude_xy = 0.3;
  second.exclude_theta = 0.1;
  const WindowMatch other = searchWindow(grid, points, second);
  ASSERT_TRUE(other.found);
  EXPECT_DOUBLE_EQ(other.score, 1.0);
  EXPECT_NEAR(other.pose.x, twin.x, 1e-9);
  EXPECT_NEAR(other.pose.y, twin.y, 1e-9);
  // A zone over both leaves only poorer fits.
  second.exclude = w.centre;
  second.exclude_xy = 1.0;
  second.min_score = 0.9;
  EXPECT_FALSE(searchWindow(grid, points, second).found);
}

TEST(BranchAndBound, NoPointsFindNothing) {
  OccupancyGrid g(0.05);
  *g.mutableCell(0, 0) = kCellOccupied;
  const MatchGrid grid(g, 3);
  EXPECT_FALSE(searchWindow(grid, {}, WindowSearch()).found);
}
