// The loop-closure search: where in a window does a scan fit a submap best?
// Branch and bound over a max-pyramid of the submap (after Olson's multi-
// resolution correlative matching and Hess et al.'s branch and bound): the exact
// best pose on the search grid, found without scoring most of the window.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "minor/occupancy_grid.h"
#include "minor/pose2d.h"

namespace minor {

/// How surely a scan point belongs in each cell of a submap (0..255: the cell's
/// darkness beyond unknown; free and never-seen cells are 0), and for each level h
/// the maximum over the 2^h x 2^h cells starting at each cell.
class MatchGrid {
 public:
  MatchGrid(const OccupancyGrid& grid, int levels);

  int levels() const { return static_cast<int>(levels_.size()); }
  double resolution() const { return resolution_; }
  /// One level: cells [x0, x0 + width) x [y0, y0 + height), row by row.
  struct Level {
    int x0 = 0, y0 = 0, width = 0, height = 0;  // cells
    std::vector<uint8_t> cells;
    /// At cell (cx, cy); 0 outside.
    uint8_t at(int cx, int cy) const {
      const int x = cx - x0, y = cy - y0;
      if (static_cast<unsigned>(x) >= static_cast<unsigned>(width) ||
          static_cast<unsigned>(y) >= static_cast<unsigned>(height))
        return 0;
      return cells[static_cast<size_t>(y) * width + x];
    }
  };

  /// Level h at cell (cx, cy); 0 outside the grid.
  uint8_t at(int h, int cx, int cy) const { return levels_[static_cast<size_t>(h)].at(cx, cy); }
  const Level& level(int h) const { return levels_[static_cast<size_t>(h)]; }
  size_t bytes() const;

 private:
  double resolution_;
  std::vector<Level> levels_;
};

struct WindowSearch {
  Pose2D centre;           // expected pose of the scan (its base) in the submap's frame
  double xy = 1.0;         // m, half-width of the square window in x and y
  double theta = 0.2;      // rad, half-width in heading
  double min_score = 0.5;  // 0..1; nothing below it is returned
  /// Candidates within `exclude_xy` and `exclude_theta` of this pose are skipped:
  /// the second search of the ambiguity check.
  std::optional<Pose2D> exclude;
  double exclude_xy = 0.0, exclude_theta = 0.0;
  /// More poses skipped the same way (the global search's further candidates).
  std::vector<Pose2D> exclude_also;
};

struct WindowMatch {
  bool found = false;
  Pose2D pose;         // best pose on the search grid
  double score = 0.0;  // mean cell value at the points, 0..1
  long evaluated = 0;  // candidates scored, all levels
};

/// The best pose of `points` (in the scan's base frame) within the window, to
/// one cell and one angular step, or nothing scoring at least min_score.
WindowMatch searchWindow(const MatchGrid& grid, const std::vector<Point2D>& points,
                         const WindowSearch& window);

}  // namespace minor
