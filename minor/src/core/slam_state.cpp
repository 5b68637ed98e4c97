#include "minor/slam_state.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "minor/binary_codec.h"
#include "minor/map_update.h"
#include "minor/slam_option_fields.h"
#include "minor/state_file.h"

namespace minor {

namespace {

bool fail(std::string* error, const std::string& what) {
  if (error)
    *error = what;
  return false;
}

void putOptional(ByteWriter* w, const std::optional<Pose2D>& p) {
  w->boolean(p.has_value());
  if (p)
    w->pose(*p);
}

std::optional<Pose2D> getOptional(ByteReader* r) {
  if (!r->boolean())
    return std::nullopt;
  return r->pose();
}

void putFloats(ByteWriter* w, const std::vector<float>& v) {
  w->u64(v.size());
  for (float x : v)
    w->f32(x);
}

std::vector<float> getFloats(ByteReader* r) {
  std::vector<float> v(r->count(4));
  for (float& x : v)
    x = r->f32();
  return v;
}

// The counters of LoopStats, in a fixed order.
template <typename Stats, typename Visit>
void forEachCounter(Stats& s, Visit&& v) {
  for (auto* c :
       {&s.searches, &s.candidates, &s.accepted, &s.rejected_score, &s.rejected_edge,
        &s.rejected_overlap, &s.rejected_ambiguous, &s.rejected_disagree, &s.rejected_residual,
        &s.partial, &s.optimizations, &s.corrections, &s.submaps_built})
    v(*c);
}

// Tiles farther out than the map may reach are damage (and would make the
// tile array allocate for the box between them).
int maxTileIndex(double resolution) {
  return static_cast<int>(kMaxMapRadius / (resolution * kTileSize)) + 2;
}

void encodeGrid(const OccupancyGrid& grid, ByteWriter* w) {
  w->f64(grid.resolution());
  std::vector<std::pair<std::pair<int, int>, const Tile*>> tiles;
  int x0, y0, x1, y1;
  if (grid.bounds(&x0, &y0, &x1, &y1))
    for (int y = y0; y <= y1; y += kTileSize)
      for (int x = x0; x <= x1; x += kTileSize)
        if (const Tile* t = grid.tile(x, y))
          tiles.push_back({{x >> kTileBits, y >> kTileBits}, t});
  w->u64(tiles.size());
  for (const auto& [xy, t] : tiles) {
    w->i32(xy.first);
    w->i32(xy.second);
    for (uint64_t bits : t->observed)
      w->u64(bits);
    for (uint16_t c : t->cells)
      w->u16(c);
  }
}

// Observed cells are written through the grid (which marks them observed and
// their coarse level stale); the rest of a tile is unknown, as it was.
bool decodeGrid(ByteReader* r, OccupancyGrid* out, std::string* error) {
  const double resolution = r->f64();
  if (!r->ok())
    return fail(error, r->error());
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    return fail(error, "the grid's resolution is not a positive number");
  OccupancyGrid grid(resolution);
  const size_t n = r->count(8 + 8 * (kTileCells / 64) + 2 * kTileCells);
  const int limit = maxTileIndex(resolution);
  std::set<std::pair<int, int>> seen;
  std::vector<uint16_t> cells(kTileCells);
  uint64_t observed[kTileCells / 64];
  for (size_t i = 0; i < n && r->ok(); ++i) {
    const int tx = r->i32(), ty = r->i32();
    for (uint64_t& bits : observed)
      bits = r->u64();
    for (uint16_t& c : cells)
      c = r->u16();
    if (!r->ok())
      break;
    if (std::abs(tx) > limit || std::abs(ty) > limit)
      return fail(error, "a grid tile lies beyond the map's reach");
    if (!seen.insert({tx, ty}).second)
      return fail(error, "a grid tile appears twice");
    OccupancyGrid::WriteCursor cursor;
    for (int c = 0; c < kTileCells; ++c)
      if ((observed[c >> 6] >> (c & 63)) & 1U)
        *grid.mutableCell((tx << kTileBits) + (c & kTileMask), (ty << kTileBits) + (c >> kTileBits),
                          &cursor) = cells[c];
  }
  if (!r->ok())
    return fail(error, r->error());
  int x0, y0, x1, y1;
  if (grid.bounds(&x0, &y0, &x1, &y1))
    grid.refreshCoarse(x0, y0, x1, y1);
  *out = std::move(grid);
  return true;
}

}  // namespace

Pose2D SlamState::endPose() const {
  if (last_raw_odom && options.use_odom)
    return map_to_odom.compose(*last_raw_odom);
  return nodes.empty() ? Pose2D() : nodes.back().pose;
}

std::string encodeState(const SlamState& s) {
  ByteWriter w;
  w.tag("OPTS");
  const auto texts = optionTexts(s.options);
  w.u64(texts.size());
  for (const auto& [name, value] : texts) {
    w.text(name);
    w.text(value);
  }

  w.tag("NODE");
  w.u64(s.nodes.size());
  for (const LoopNode& n : s.nodes) {
    w.f64(n.stamp);
    w.pose(n.pose);
    for (double v : n.information)
      w.f64(v);
    w.boolean(n.scan != nullptr);
    if (n.scan) {
      w.f32(n.scan->origin_x);
      w.f32(n.scan->origin_y);
      putFloats(&w, n.scan->hits);
      putFloats(&w, n.scan->clears);
    }
  }

  w.tag("LOOP");
  w.u64(s.closures.size());
  for (const LoopClosure& c : s.closures) {
    w.i32(c.from);
    w.i32(c.to);
    w.pose(c.measurement);
    for (int i = 0; i < 9; ++i)
      w.f64(c.information(i / 3, i % 3));
    w.f64(c.score);
    w.f64(c.overlap);
    w.boolean(c.enabled);
    w.f64(c.residual);
    w.boolean(c.partial);
  }
  w.u64(s.optimized.size());
  for (const Pose2D& p : s.optimized)
    w.pose(p);
  forEachCounter(s.loop_stats, [&](size_t c) { w.u64(c); });
  w.f64(s.loop_stats.max_residual);
  w.f64(s.loop_stats.last_correction);
  w.boolean(s.loop_stats.disagree);

  w.tag("GRID");
  encodeGrid(s.grid, &w);

  w.tag("FILT");
  w.pose(s.last_motion);
  putOptional(&w, s.filter_odom);
  w.f64(s.filter_stamp);
  w.f64(s.filter_interval);

  w.tag("TRAJ");
  w.u64(s.scans.size());
  for (const ScanStamp& t : s.scans) {
    w.f64(t.stamp);
    putOptional(&w, t.odom);
    w.boolean(t.updated);
  }
  w.u64(s.tracked.size());
  for (const TrackedMotion& t : s.tracked) {
    w.f64(t.stamp);
    w.pose(t.motion);
  }

  w.tag("ODOM");
  w.pose(s.map_to_odom);
  putOptional(&w, s.last_update_odom);
  putOptional(&w, s.last_update_raw_odom);
  putOptional(&w, s.last_raw_odom);
  w.f64(s.last_stamp);
  w.pose(s.odom_fix);
  w.boolean(s.odom_fixed);
  w.tag("DONE");
  return w.take();
}

bool decodeState(const std::string& payload, SlamState* out, std::string* error) {
  ByteReader r(payload);
  SlamState s;
  auto bad = [&](const std::string& what) {
    return fail(error, "bad state payload: " + (r.ok() ? what : r.error()));
  };

  r.tag("OPTS");
  std::vector<std::pair<std::string, std::string>> texts(r.count(16));
  for (auto& kv : texts) {
    kv.first = r.text();
    kv.second = r.text();
  }
  if (!r.ok())
    return bad("");
  setOptionTexts(texts, &s.options, &s.unread_options);

  r.tag("NODE");
  s.nodes.resize(r.count(8 * 13 + 1));
  for (LoopNode& n : s.nodes) {
    n.stamp = r.f64();
    n.pose = r.pose();
    for (double& v : n.information)
      v = r.f64();
    if (r.boolean()) {
      auto scan = std::make_shared<CompactScan>();
      scan->origin_x = r.f32();
      scan->origin_y = r.f32();
      scan->hits = getFloats(&r);
      scan->clears = getFloats(&r);
      if (scan->hits.size() % 2 || scan->clears.size() % 2)
        return bad("a scan has an odd number of coordinates");
      n.scan = std::move(scan);
    }
    if (!r.ok())
      return bad("");
  }

  r.tag("LOOP");
  s.closures.resize(r.count(4 + 4 + 8 * 15 + 2));
  for (LoopClosure& c : s.closures) {
    c.from = r.i32();
    c.to = r.i32();
    c.measurement = r.pose();
    for (int i = 0; i < 9; ++i)
      c.information(i / 3, i % 3) = r.f64();
    c.score = r.f64();
    c.overlap = r.f64();
    c.enabled = r.boolean();
    c.residual = r.f64();
    c.partial = r.boolean();
    const int n = static_cast<int>(s.nodes.size());
    if (r.ok() && (c.from < 0 || c.to < 0 || c.from >= n || c.to >= n))
      return bad("a loop closure names a node that is not there");
  }
  s.optimized.resize(r.count(24));
  for (Pose2D& p : s.optimized)
    p = r.pose();
  forEachCounter(s.loop_stats, [&](size_t& c) { c = static_cast<size_t>(r.u64()); });
  s.loop_stats.max_residual = r.f64();
  s.loop_stats.last_correction = r.f64();
  s.loop_stats.disagree = r.boolean();
  if (!r.ok())
    return bad("");
  if (s.optimized.size() > s.nodes.size())
    return bad("more optimised poses than nodes");

  r.tag("GRID");
  if (!r.ok())
    return bad("");
  std::string grid_error;
  if (!decodeGrid(&r, &s.grid, &grid_error))
    return bad(grid_error);
  if (s.grid.resolution() != s.options.resolution)
    return bad("the grid's resolution is not the saved parameters'");

  r.tag("FILT");
  s.last_motion = r.pose();
  s.filter_odom = getOptional(&r);
  s.filter_stamp = r.f64();
  s.filter_interval = r.f64();

  r.tag("TRAJ");
  s.scans.resize(r.count(8 + 1 + 1));
  for (ScanStamp& t : s.scans) {
    t.stamp = r.f64();
    t.odom = getOptional(&r);
    t.updated = r.boolean();
  }
  s.tracked.resize(r.count(32));
  for (TrackedMotion& t : s.tracked) {
    t.stamp = r.f64();
    t.motion = r.pose();
  }
  if (!r.ok())
    return bad("");
  const size_t updates = static_cast<size_t>(
      std::count_if(s.scans.begin(), s.scans.end(), [](const ScanStamp& t) { return t.updated; }));
  if (updates != s.nodes.size())
    return bad(std::to_string(updates) + " updated scans for " + std::to_string(s.nodes.size()) +
               " nodes");

  r.tag("ODOM");
  s.map_to_odom = r.pose();
  s.last_update_odom = getOptional(&r);
  s.last_update_raw_odom = getOptional(&r);
  s.last_raw_odom = getOptional(&r);
  s.last_stamp = r.f64();
  s.odom_fix = r.pose();
  s.odom_fixed = r.boolean();
  r.tag("DONE");
  if (!r.ok())
    return bad("");
  if (r.left() != 0)
    return bad(std::to_string(r.left()) + " bytes after the end");
  if (s.nodes.empty())
    return bad("no node (nothing was mapped)");
  *out = std::move(s);
  return true;
}

bool saveStateFile(const SlamState& state, const std::string& path, std::string* error) {
  if (state.nodes.empty())
    return fail(error, "nothing mapped yet: no state to save");
  return writeStateFile(path, encodeState(state), error);
}

bool loadStateFile(const std::string& path, SlamState* out, std::string* error) {
  std::string payload;
  if (!readStateFile(path, &payload, error))
    return false;
  SlamState state;
  std::string why;
  if (!decodeState(payload, &state, &why))
    return fail(error, path + ": " + why);
  *out = std::move(state);
  return true;
}

bool checkResumeOptions(const SlamOptions& saved, const SlamOptions& now,
                        std::vector<std::string>* differences, std::string* error) {
  const auto a = optionTexts(saved), b = optionTexts(now);
  auto text = [](const std::vector<std::pair<std::string, std::string>>& t, const char* name) {
    for (const auto& kv : t)
      if (kv.first == name)
        return kv.second;
    return std::string();
  };
  if (saved.resolution != now.resolution)
    return fail(error, "the state was saved at resolution " + text(a, "resolution") +
                           " m, this run maps at " + text(b, "resolution") +
                           " m: its grid cannot be continued (set resolution to the saved one)");
  for (size_t i = 0; i < a.size() && i < b.size(); ++i)
    if (a[i].second != b[i].second && a[i].first != "threads" && differences)
      differences->push_back(a[i].first + ": saved " + a[i].second + ", now " + b[i].second);
  return true;
}

}  // namespace minor
