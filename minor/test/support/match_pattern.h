// A synthetic target for the branch-and-bound search: an irregular pattern of
// points (two walls of different lengths and three posts), marked as occupied
// cells of a grid where the scan pose puts them, and seen from that pose.
#pragma once

#include <vector>

#include "minor/occupancy_grid.h"
#include "minor/pose2d.h"

namespace minor {

/// The pattern in the scan's frame, at cell centres of a 5 cm grid.
inline std::vector<Point2D> matchPattern() {
  std::vector<Point2D> p;
  const double r = 0.05;
  for (int i = 0; i < 40; ++i)
    p.push_back({(i + 0.5) * r, 0.5 * r});
  for (int j = 1; j < 24; ++j)
    p.push_back({0.5 * r, (j + 0.5) * r});
  for (const auto& post : {std::pair<int, int>{26, 14}, {12, 18}, {36, 22}})
    p.push_back({(post.first + 0.5) * r, (post.second + 0.5) * r});
  return p;
}

/// Marks `points` seen from `pose` as occupied cells of `grid`, each with the
/// `spread` cells around it (0: the cell alone).
inline void markPattern(const std::vector<Point2D>& points, const Pose2D& pose, int spread,
                        OccupancyGrid* grid) {
  for (const Point2D& p : points) {
    const Point2D q = pose.transform(p);
    const int cx = grid->cellIndex(q.x), cy = grid->cellIndex(q.y);
    for (int dy = -spread; dy <= spread; ++dy)
      for (int dx = -spread; dx <= spread; ++dx)
        *grid->mutableCell(cx + dx, cy + dy) = kCellOccupied;
  }
}

}  // namespace minor
