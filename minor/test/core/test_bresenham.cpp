#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "minor/bresenham.h"

namespace {

using Cells = std::vector<std::pair<int, int>>;

Cells trace(int x0, int y0, int x1, int y1) {
  Cells c;
  minor::traceLine(x0, y0, x1, y1, [&](int x, int y, int, int) {
    c.emplace_back(x, y);
    return true;
  });
  return c;
}

// Brute force: one cell per step along the major axis, the minor coordinate the
// nearest one to the ideal line (exact halves rounded toward the start).
Cells reference(int x0, int y0, int x1, int y1) {
  Cells c;
  const int dx = x1 - x0, dy = y1 - y0;
  const int n = std::max(std::abs(dx), std::abs(dy));
  if (n == 0)
    return {{x0, y0}};
  for (int i = 0; i <= n; ++i) {
    if (std::abs(dx) >= std::abs(dy)) {
      const int x = x0 + (dx > 0 ? i : -i);
      const double t = static_cast<double>(i) * std::abs(dy) / std::abs(dx);
      const int off = static_cast<int>(std::ceil(t - 0.5));
      c.emplace_back(x, y0 + (dy >= 0 ? off : -off));
    } else {
      const int y = y0 + (dy > 0 ? i : -i);
      const double t = static_cast<double>(i) * std::abs(dx) / std::abs(dy);
      const int off = static_cast<int>(std::ceil(t - 0.5));
      c.emplace_back(x0 + (dx >= 0 ? off : -off), y);
    }
  }
  return c;
}

TEST(Bresenham, MatchesBruteForceInAllOctants) {
  int lines = 0;
  for (int x1 = -13; x1 <= 13; ++x1)
    for (int y1 = -13; y1 <= 13; ++y1) {
      const int x0 = 3, y0 = -2;
      EXPECT_EQ(trace(x0, y0, x0 + x1, y0 + y1), reference(x0, y0, x0 + x1, y0 + y1))
          << "to offset " << x1 << "," << y1;
      ++lines;
    }
  EXPECT_EQ(lines, 27 * 27);
}

TEST(Bresenham, DegenerateLines) {
  EXPECT_EQ(trace(5, 5, 5, 5), (Cells{{5, 5}}));
  EXPECT_EQ(trace(0, 0, 4, 0), (Cells{{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}}));
  EXPECT_EQ(trace(0, 0, 0, -3), (Cells{{0, 0}, {0, -1}, {0, -2}, {0, -3}}));
  EXPECT_EQ(trace(0, 0, -3, -3), (Cells{{0, 0}, {-1, -1}, {-2, -2}, {-3, -3}}));
}

TEST(Bresenham, ConnectedAndEndsIncluded) {
  const Cells c = trace(-7, 11, 23, -4);
  ASSERT_FALSE(c.empty());
  EXPECT_EQ(c.front(), std::make_pair(-7, 11));
  EXPECT_EQ(c.back(), std::make_pair(23, -4));
  for (size_t i = 1; i < c.size(); ++i) {
    EXPECT_LE(std::abs(c[i].first - c[i - 1].first), 1);
    EXPECT_LE(std::abs(c[i].second - c[i - 1].second), 1);
  }
}

TEST(Bresenham, StepsAndEarlyStop) {
  int calls = 0, last_n = -1;
  minor::traceLine(0, 0, 10, 3, [&](int, int, int i, int n) {
    EXPECT_EQ(i, calls);
    last_n = n;
    return ++calls < 4;
  });
  EXPECT_EQ(calls, 4);
  EXPECT_EQ(last_n, 10);
}

}  // namespace
