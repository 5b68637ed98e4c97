// Integer Bresenham line traversal, all octants.
#pragma once

#include <cstdlib>

namespace minor {

/// Calls visit(x, y, i, n) for every cell of the line from (x0, y0) to (x1, y1), both
/// ends included, where i counts steps from 0 and n is the number of steps (the
/// line's Chebyshev length). Stops early if visit returns false.
template <typename Visit>
void traceLine(int x0, int y0, int x1, int y1, Visit&& visit) {
  const int dx = std::abs(x1 - x0), dy = std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  const int n = dx > dy ? dx : dy;
  int x = x0, y = y0;
  if (dx >= dy) {
    int err = 2 * dy - dx;
    for (int i = 0; i <= n; ++i) {
      if (!visit(x, y, i, n))
        return;
      if (err > 0) {
        y += sy;
        err -= 2 * dx;
      }
      err += 2 * dy;
      x += sx;
    }
  } else {
    int err = 2 * dx - dy;
    for (int i = 0; i <= n; ++i) {
      if (!visit(x, y, i, n))
        return;
      if (err > 0) {
        x += sx;
        err -= 2 * dy;
      }
      err += 2 * dx;
      y += sy;
    }
  }
}

}  // namespace minor
