// The tiled, incremental render gives the map a dense render of the
// whole history would, cell for cell, however it got there.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>

#include "minor/bresenham.h"
#include "minor/map_renderer.h"
#include "minor/render_grid.h"
#include "synthetic_world.h"
#include "temp_dir.h"

using namespace minor;

namespace {

// The reference: the dense render the map was drawn with before tiles (one box
// over every end point, counts in two arrays the size of the box).
DenseMap denseRender(const std::vector<PosedScan>& scans, double resolution,
                     const RenderOptions& options) {
  const double inv = 1.0 / resolution;
  auto cellOf = [&](double v) { return static_cast<int>(std::floor(v * inv)); };
  int x0 = std::numeric_limits<int>::max(), y0 = x0;
  int x1 = std::numeric_limits<int>::min(), y1 = x1;
  auto grow = [&](const Point2D& p) {
    x0 = std::min(x0, cellOf(p.x));
    y0 = std::min(y0, cellOf(p.y));
    x1 = std::max(x1, cellOf(p.x));
    y1 = std::max(y1, cellOf(p.y));
  };
  for (const PosedScan& s : scans) {
    grow(s.pose.transform({s.scan->origin_x, s.scan->origin_y}));
    for (const auto* v : {&s.scan->hits, &s.scan->clears})
      for (size_t i = 0; i + 1 < v->size(); i += 2)
        grow(s.pose.transform({(*v)[i], (*v)[i + 1]}));
  }
  DenseMap m;
  m.resolution = resolution;
  x0 -= options.margin;
  y0 -= options.margin;
  x1 += options.margin;
  y1 += options.margin;
  m.width = x1 - x0 + 1;
  m.height = y1 - y0 + 1;
  m.origin_x = x0 * resolution;
  m.origin_y = y0 * resolution;
  const size_t n = static_cast<size_t>(m.width) * m.height;
  std::vector<int> hits(n, 0), visits(n, 0);
  auto at = [&](int cx, int cy) { return static_cast<size_t>(cy - y0) * m.width + (cx - x0); };
  for (const PosedScan& s : scans) {
    const Point2D o = s.pose.transform({s.scan->origin_x, s.scan->origin_y});
    for (int kind = 0; kind < 2; ++kind) {
      const std::vector<float>& v = kind == 0 ? s.scan->hits : s.scan->clears;
      for (size_t i = 0; i + 1 < v.size(); i += 2) {
        const Point2D e = s.pose.transform({v[i], v[i + 1]});
        traceLine(cellOf(o.x), cellOf(o.y), cellOf(e.x), cellOf(e.y),
                  [&](int x, int y, int k, int last) {
                    ++visits[at(x, y)];
                    if (kind == 0 && k == last)
                      ++hits[at(x, y)];
                    return true;
                  });
      }
    }
  }
  m.occupancy.assign(n, -1);
  const int r = options.peak_radius;
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x) {
      const size_t i = static_cast<size_t>(y) * m.width + x;
      if (visits[i] == 0)
        continue;
      bool occupied = static_cast<double>(hits[i]) / visits[i] >= options.occupied_threshold;
      if (occupied && options.peak_fraction > 0.0) {
        int peak = 0;
        for (int dy = -r; dy <= r; ++dy)
          for (int dx = -r; dx <= r; ++dx)
            if (x + dx >= 0 && y + dy >= 0 && x + dx < m.width && y + dy < m.height)
              peak = std::max(peak, hits[static_cast<size_t>(y + dy) * m.width + x + dx]);
        occupied = hits[i] >= options.peak_fraction * peak;
      }
      m.occupancy[i] = occupied ? 100 : 0;
    }
  return m;
}

// A run through two rooms and the corridor between them, long enough that rays
// cross many tiles in every direction, with no-return beams that clear.
std::vector<PosedScan> run(uint64_t seed, int scans, double drift = 0.0) {
  SyntheticWorld w;
  w.addPolygon({{-6.0, -3.0},
                {-1.0, -3.0},
                {-1.0, -0.6},
                {5.0, -0.6},
                {5.0, -3.0},
                {10.0, -3.0},
                {10.0, 3.0},
                {5.0, 3.0},
                {5.0, 0.6},
                {-1.0, 0.6},
                {-1.0, 3.0},
                {-6.0, 3.0}});
  w.addBox(-3.5, 1.2, 0.4, 0.3);
  w.addBox(7.5, -1.5, 0.3, 0.5);
  Rng rng(seed);
  std::vector<PosedScan> out;
  ScanOptions opt;
  opt.no_return_clear_range = 2.0;
  for (int i = 0; i < scans; ++i) {
    const double t = static_cast<double>(i) / scans;
    const Pose2D pose(-5.0 + 14.0 * t,
                      1.5 * std::sin(9.0 * t) * (std::abs(-5.0 + 14.0 * t - 2) > 3),
                      0.3 * i + drift * i);
    ScanPoints pts;
    EXPECT_EQ(convertScan(w.scan(pose, 360, -kPi, kPi / 180, 0.12, 8.0, 0.02, &rng), LaserMount(),
                          opt, &pts),
              ScanStatus::kOk);
    out.push_back({pose, std::make_shared<const CompactScan>(compactScan(pts))});
  }
  return out;
}

// Where the two maps overlap they agree; outside `small` the other is unknown.
void expectSameCells(const DenseMap& big, const DenseMap& small, const char* what) {
  const int ox = static_cast<int>(std::lround((small.origin_x - big.origin_x) / big.resolution));
  const int oy = static_cast<int>(std::lround((small.origin_y - big.origin_y) / big.resolution));
  ASSERT_GE(ox, 0) << what;
  ASSERT_GE(oy, 0) << what;
  ASSERT_LE(ox + small.width, big.width) << what;
  ASSERT_LE(oy + small.height, big.height) << what;
  size_t differ = 0, known = 0;
  for (int y = 0; y < big.height; ++y)
    for (int x = 0; x < big.width; ++x) {
      const int8_t b = big.occupancy[static_cast<size_t>(y) * big.width + x];
      const int sx = x - ox, sy = y - oy;
      const bool in = sx >= 0 && sy >= 0 && sx < small.width && sy < small.height;
      const int8_t s = in ? small.occupancy[static_cast<size_t>(sy) * small.width + sx] : -1;
      differ += b != s;
      known += s >= 0;
    }
  EXPECT_EQ(differ, 0u) << what;
  EXPECT_GT(known, 5000u) << what;
}

// What a message or a file gets from the renderer.
DenseMap materialize(const OccupancyRows& rows) {
  DenseMap m;
  m.width = rows.width;
  m.height = rows.height;
  m.resolution = rows.resolution;
  m.origin_x = rows.origin_x;
  m.origin_y = rows.origin_y;
  m.occupancy.resize(static_cast<size_t>(m.width) * m.height);
  for (int y = 0; y < m.height; ++y)
    rows.row(y, &m.occupancy[static_cast<size_t>(y) * m.width]);
  return m;
}

void expectSameMap(const DenseMap& a, const DenseMap& b, const char* what) {
  EXPECT_EQ(a.width, b.width) << what;
  EXPECT_EQ(a.height, b.height) << what;
  EXPECT_DOUBLE_EQ(a.origin_x, b.origin_x) << what;
  EXPECT_DOUBLE_EQ(a.origin_y, b.origin_y) << what;
  EXPECT_EQ(a.occupancy, b.occupancy) << what;
}

}  // namespace

TEST(MapRenderer, TiledRenderEqualsTheDenseRenderCellForCell) {
  const auto scans = run(1, 120);
  RenderOptions opt;
  const DenseMap dense = denseRender(scans, 0.05, opt);
  const DenseMap tiled = renderMap(scans, 0.05, opt);
  ASSERT_EQ(tiled.width, dense.width);
  ASSERT_EQ(tiled.height, dense.height);
  EXPECT_DOUBLE_EQ(tiled.origin_x, dense.origin_x);
  EXPECT_DOUBLE_EQ(tiled.origin_y, dense.origin_y);
  EXPECT_EQ(tiled.occupancy, dense.occupancy);
  // And without the peak rule, and at another resolution.
  opt.peak_fraction = 0.0;
  EXPECT_EQ(renderMap(scans, 0.05, opt).occupancy, denseRender(scans, 0.05, opt).occupancy);
  EXPECT_EQ(renderMap(scans, 0.1, RenderOptions()).occupancy,
            denseRender(scans, 0.1, RenderOptions()).occupancy);
}

TEST(MapRenderer, IncrementalRenderEqualsAFullReRender) {
  const auto all = run(2, 150);
  MapRenderer r(0.05, RenderOptions());
  // Scan by scan, a few at a time, with the image brought up to date in between.
  for (size_t n = 1; n <= all.size(); n += 7) {
    const std::vector<PosedScan> now(all.begin(), all.begin() + static_cast<long>(n));
    r.sync(now);
    if (n % 3 == 1)
      r.image();
  }
  r.sync(all);
  const DenseMap full = renderMap(all, 0.05);
  EXPECT_EQ(denseOccupancy(r.grid()).occupancy, full.occupancy);
  expectSameCells(r.image(), full, "image after new scans");
}

// What an optimisation or a change of best lineage does: the later half of the
// history moves, and only that half is re-cast.
TEST(MapRenderer, MovedScansAreReCastAndOnlyThey) {
  const auto before = run(3, 120);
  std::vector<PosedScan> after = before;
  for (size_t i = 60; i < after.size(); ++i)
    after[i].pose = Pose2D(0.07, -0.04, 0.01).compose(after[i].pose);
  MapRenderer r(0.05, RenderOptions());
  r.sync(before);
  r.image();
  const MapRenderer::SyncStats s = r.sync(after);
  EXPECT_EQ(s.removed, 60u);
  EXPECT_EQ(s.cast, 60u);
  expectSameCells(r.image(), renderMap(after, 0.05), "image after moved scans");
  EXPECT_EQ(denseOccupancy(r.grid()).occupancy, renderMap(after, 0.05).occupancy);
  // A shorter history (another lineage, fewer updates) drops the rest.
  const std::vector<PosedScan> shorter(after.begin(), after.begin() + 80);
  const MapRenderer::SyncStats s2 = r.sync(shorter);
  EXPECT_EQ(s2.removed, 40u);
  EXPECT_EQ(s2.cast, 0u);
  expectSameCells(r.image(), renderMap(shorter, 0.05), "image after a shorter history");
  // The files' box is exact again: the cells the shorter history reaches.
  expectSameMap(materialize(occupancyRows(r.grid())), renderMap(shorter, 0.05), "file rows");
}

// An optimisation nudges every pose: a scan whose farthest point would move by
// less than a quarter of a cell stays cast where it was, and nudges never add up
// unseen (they are measured from where the scan was cast).
TEST(MapRenderer, ScansNudgedByLessThanAQuarterCellAreNotReCast) {
  const auto before = run(5, 40);
  MapRenderer r(0.05, RenderOptions());
  r.sync(before);
  // 3 mm and 0.0001 rad: at the scans' 8 m reach, under a quarter of 0.05 m.
  std::vector<PosedScan> nudged = before;
  for (auto& s : nudged)
    s.pose = Pose2D(s.pose.x + 0.003, s.pose.y, s.pose.theta + 0.0001);
  MapRenderer::SyncStats s = r.sync(nudged);
  EXPECT_EQ(s.cast, 0u);
  EXPECT_EQ(s.removed, 0u);
  EXPECT_EQ(r.cast()[7].pose.x, before[7].pose.x);  // still cast from where it was
  // Four more nudges the same way: the fourth takes them past the tolerance.
  size_t recast = 0;
  for (int k = 2; k <= 5; ++k) {
    for (size_t i = 0; i < nudged.size(); ++i)
      nudged[i].pose =
          Pose2D(before[i].pose.x + 0.003 * k, before[i].pose.y, before[i].pose.theta + 0.0001 * k);
    s = r.sync(nudged);
    recast += s.cast;
    if (k < 4) {
      EXPECT_EQ(s.cast, 0u) << k;
    }
  }
  EXPECT_EQ(recast, before.size());
  // A turn that moves an 8 m point by 2 cm is re-cast although the base moved by 0.
  std::vector<PosedScan> turned = nudged;
  turned[3].pose.theta += 0.0025;
  s = r.sync(turned);
  EXPECT_EQ(s.cast, 1u);
  EXPECT_EQ(denseOccupancy(r.grid()).occupancy, renderMap(r.cast(), 0.05).occupancy);
}

TEST(MapRenderer, AnEmptyHistoryEmptiesTheImage) {
  MapRenderer r(0.05, RenderOptions());
  r.sync(run(4, 30));
  EXPECT_GT(r.image().width, 100);
  r.sync({});
  const DenseMap& m = r.image();
  EXPECT_EQ(m.width, 1);
  EXPECT_EQ(m.occupancy, std::vector<int8_t>{-1});
}

// The file writers stream the tiles row by row: the PGM written from the grid is
// the PGM written from its dense copy.
TEST(MapRenderer, FilesStreamedFromTilesEqualFilesFromTheDenseMap) {
  const auto scans = run(5, 80);
  RenderGrid grid(0.05, RenderOptions());
  for (const PosedScan& s : scans)
    grid.add(s.pose, *s.scan);
  const DenseMap dense = denseOccupancy(grid);
  const TempDir dir;
  const std::string a = dir.file("minor_stream_a"), b = dir.file("minor_stream_b");
  std::string err;
  ASSERT_TRUE(saveMapServerFiles(occupancyRows(grid), a, SaveThresholds(), &err)) << err;
  ASSERT_TRUE(saveMapServerFiles(occupancyRows(dense), b, SaveThresholds(), &err)) << err;
  ASSERT_TRUE(savePng(occupancyRows(grid), a + ".png", {{0.0, 0.0}}, &err)) << err;
  ASSERT_TRUE(savePng(occupancyRows(dense), b + ".png", {{0.0, 0.0}}, &err)) << err;
  auto read = [](const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  EXPECT_EQ(read(a + ".pgm"), read(b + ".pgm"));
  EXPECT_EQ(read(a + ".png"), read(b + ".png"));
}

// The renderer drew whatever the poses said; a pose far outside the map
// area is left out, as the grid already left it out.
TEST(MapRenderer, TheRendererLeavesOutPosesBeyondTheMapArea) {
  auto scan = std::make_shared<CompactScan>();
  scan->hits = {1.0f, 0.0f, 0.0f, 1.0f};
  std::vector<PosedScan> scans = {
      {Pose2D(0, 0, 0), scan}, {Pose2D(1e5, -1e5, 0), scan}, {Pose2D(std::nan(""), 0, 0), scan}};
  const DenseMap m = renderMap(scans, 0.05);
  EXPECT_LT(m.width, 100);
  EXPECT_LT(m.height, 100);
}
