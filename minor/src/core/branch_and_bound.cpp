#include "minor/branch_and_bound.h"

#include <algorithm>
#include <cmath>

namespace minor {

MatchGrid::MatchGrid(const OccupancyGrid& grid, int levels) : resolution_(grid.resolution()) {
  levels = std::max(1, levels);
  int bx0, by0, bx1, by1;
  Level base;
  if (grid.bounds(&bx0, &by0, &bx1, &by1)) {
    base.x0 = bx0;
    base.y0 = by0;
    base.width = bx1 - bx0 + 1;
    base.height = by1 - by0 + 1;
    base.cells.assign(static_cast<size_t>(base.width) * base.height, 0);
    // Tile by tile (the bounds are whole tiles): a tile never written is all zeros.
    for (int ty = by0; ty <= by1; ty += kTileSize)
      for (int tx = bx0; tx <= bx1; tx += kTileSize) {
        const Tile* t = grid.tile(tx, ty);
        if (!t)
          continue;
        for (int c = 0; c < kTileCells; ++c) {
          if (!((t->observed[c >> 6] >> (c & 63)) & 1U))
            continue;
          // Darker than unknown is evidence of an obstacle; free and unknown are not.
          const int v = (static_cast<int>(kCellUnknown) - t->cells[c]) / 128;
          const int x = tx + (c & kTileMask) - bx0, y = ty + (c >> kTileBits) - by0;
          base.cells[static_cast<size_t>(y) * base.width + x] =
              static_cast<uint8_t>(std::clamp(v, 0, 255));
        }
      }
  }
  levels_.push_back(std::move(base));
  // Level h holds the maximum over the 2^h x 2^h cells starting at each cell:
  // the maximum of four cells of level h - 1, 2^(h-1) apart, taken as two
  // passes of two (along rows, then along columns) over whole rows at a time.
  std::vector<uint8_t> rows;
  for (int h = 1; h < levels; ++h) {
    const Level& prev = levels_.back();
    const int half = 1 << (h - 1);
    Level l;
    l.x0 = prev.x0 - half;
    l.y0 = prev.y0 - half;
    l.width = prev.width + half;
    l.height = prev.height + half;
    const size_t w = static_cast<size_t>(l.width), pw = static_cast<size_t>(prev.width);
    // rows[y][x]: the maximum of prev's cells x - half and x of its row y (0 outside).
    rows.assign(w * static_cast<size_t>(prev.height), 0);
    for (int y = 0; y < prev.height; ++y) {
      const uint8_t* src = prev.cells.data() + static_cast<size_t>(y) * pw;
      uint8_t* dst = rows.data() + static_cast<size_t>(y) * w;
      std::copy(src, src + pw, dst);
      for (size_t x = 0; x < pw; ++x)
        dst[x + half] = std::max(dst[x + half], src[x]);
    }
    // l's row y: the maximum of rows y - half and y (0 outside).
    l.cells.assign(w * static_cast<size_t>(l.height), 0);
    for (int y = 0; y < prev.height; ++y) {
      const uint8_t* src = rows.data() + static_cast<size_t>(y) * w;
      std::copy(src, src + w, l.cells.data() + static_cast<size_t>(y) * w);
    }
    for (int y = 0; y < prev.height; ++y) {
      const uint8_t* src = rows.data() + static_cast<size_t>(y) * w;
      uint8_t* dst = l.cells.data() + static_cast<size_t>(y + half) * w;
      for (size_t x = 0; x < w; ++x)
        dst[x] = std::max(dst[x], src[x]);
    }
    levels_.push_back(std::move(l));
  }
}

size_t MatchGrid::bytes() const {
  size_t n = 0;
  for (const Level& l : levels_)
    n += l.cells.size();
  return n;
}

namespace {

struct Candidate {
  int angle;   // index into the rotated scans
  int dx, dy;  // cells: the start of the node's block of translations
  double score;
};

struct Search {
  const MatchGrid& grid;
  const WindowSearch& window;
  std::vector<std::vector<std::pair<int, int>>> scans;  // cells of the points at each angle
  std::vector<double> angles;
  int half;   // cells: translations in [-half, half] ...
  int reach;  // ... are offsets 0 .. reach = 2 half from the window's corner
  double best_score;
  Candidate best{0, 0, 0, -1.0};
  long evaluated = 0;

  double score(int h, const Candidate& c) {
    ++evaluated;
    // The level's frame and the candidate's offset folded once, out of the loop.
    const MatchGrid::Level& l = grid.level(h);
    const int ox = c.dx - l.x0, oy = c.dy - l.y0;
    const unsigned w = static_cast<unsigned>(l.width), ht = static_cast<unsigned>(l.height);
    const uint8_t* cells = l.cells.data();
    const std::vector<std::pair<int, int>>& cs = scans[static_cast<size_t>(c.angle)];
    long sum = 0;
    for (const auto& p : cs) {
      const unsigned x = static_cast<unsigned>(p.first + ox),
                     y = static_cast<unsigned>(p.second + oy);
      if (x < w && y < ht)
        sum += cells[static_cast<size_t>(y) * w + x];
    }
    return static_cast<double>(sum) / (255.0 * static_cast<double>(cs.size()));
  }

  bool excluded(const Candidate& c) const {
    if (!window.exclude && window.exclude_also.empty())
      return false;
    const double r = grid.resolution();
    const double x = window.centre.x + (c.dx - half) * r, y = window.centre.y + (c.dy - half) * r;
    const double a = angles[static_cast<size_t>(c.angle)];
    auto near = [&](const Pose2D& e) {
      return std::hypot(x - e.x, y - e.y) < window.exclude_xy &&
             std::abs(normalizeAngle(a - e.theta)) < window.exclude_theta;
    };
    if (window.exclude && near(*window.exclude))
      return true;
    for (const Pose2D& e : window.exclude_also)
      if (near(e))
        return true;
    return false;
  }

  // Best-first depth-first descent: a block is only opened while its bound can
  // still beat the best leaf found.
  void branch(int h, const Candidate& c) {
    if (c.score <= best_score)
      return;
    if (h == 0) {
      if (!excluded(c)) {
        best = c;
        best_score = c.score;
      }
      return;
    }
    const int step = 1 << (h - 1);
    Candidate children[4];
    int n = 0;
    for (int oy : {0, step})
      for (int ox : {0, step}) {
        Candidate k{c.angle, c.dx + ox, c.dy + oy, 0.0};
        if (k.dx > reach || k.dy > reach)
          continue;
        k.score = score(h - 1, k);
        children[n++] = k;
      }
    for (int i = 1; i < n; ++i)  // best first (insertion sort: four at most)
      for (int k = i; k > 0 && children[k].score > children[k - 1].score; --k)
        std::swap(children[k], children[k - 1]);
    for (int i = 0; i < n; ++i)
      branch(h - 1, children[i]);
  }
};

}  // namespace

WindowMatch searchWindow(const MatchGrid& grid, const std::vector<Point2D>& points,
                         const WindowSearch& window) {
  WindowMatch result;
  if (points.empty())
    return result;
  const double r = grid.resolution();
  double far = r;
  for (const Point2D& p : points)
    far = std::max(far, std::hypot(p.x, p.y));
  // One angular step moves the farthest point by about one cell.
  const double step = std::clamp(std::acos(1.0 - r * r / (2.0 * far * far)), 1e-4, 0.05);
  const int turns = static_cast<int>(std::ceil(window.theta / step));
  const int half = static_cast<int>(std::ceil(window.xy / r));
  Search s{grid, window, {}, {}, half, 2 * half, window.min_score};
  for (int k = -turns; k <= turns; ++k) {
    const double a = window.centre.theta + k * step;
    const double c = std::cos(a), sn = std::sin(a);
    std::vector<std::pair<int, int>> cells;
    cells.reserve(points.size());
    for (const Point2D& p : points)
      cells.emplace_back(
          static_cast<int>(std::floor((c * p.x - sn * p.y + window.centre.x - half * r) / r)),
          static_cast<int>(std::floor((sn * p.x + c * p.y + window.centre.y - half * r) / r)));
    s.scans.push_back(std::move(cells));
    s.angles.push_back(normalizeAngle(a));
  }
  int top = 0;
  while (top + 1 < grid.levels() && (1 << top) < s.reach + 1)
    ++top;
  std::vector<Candidate> start;
  for (size_t k = 0; k < s.scans.size(); ++k)
    for (int dy = 0; dy <= s.reach; dy += 1 << top)
      for (int dx = 0; dx <= s.reach; dx += 1 << top) {
        Candidate c{static_cast<int>(k), dx, dy, 0.0};
        c.score = s.score(top, c);
        start.push_back(c);
      }
  std::sort(start.begin(), start.end(),
            [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  for (const Candidate& c : start)
    s.branch(top, c);
  result.evaluated = s.evaluated;
  if (s.best.score < 0.0)
    return result;
  result.found = true;
  result.score = s.best.score;
  result.pose =
      Pose2D(window.centre.x + (s.best.dx - half) * r, window.centre.y + (s.best.dy - half) * r,
             s.angles[static_cast<size_t>(s.best.angle)]);
  return result;
}

}  // namespace minor
