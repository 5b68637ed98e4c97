// Memory and time over a long run in a big building: a 400 m x 400 m
// ring corridor with rooms on both sides, driven once around with a 180-degree,
// 50 m laser, the core doing what the live node does (the travel gate, the
// filter, tracking, and a map update every 2 s of data: the render synced with
// the best history and the OccupancyGrid's cells updated). Prints peak RSS, the
// map-update time and scans/s at 10 %, 50 % and 100 % of the run.
//
// RATE paces the scans as `rosbag play -r RATE` would (0: as fast as the machine
// goes), so that loop-closure results come as late as they would live. `loop`
// drives the core as the live node does; `await` as slam_offline does (every
// loop-closure result awaited at its update); `noloop` without loop closure.
//
//   benchmark_building [SCANS] [PARTICLES] [loop|await|noloop] [RATE]
//   (defaults 5200, 12, loop, 0)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <unordered_set>
#include <vector>

#include "minor/map_renderer.h"
#include "minor/mapper.h"
#include "ring_corridor.h"

namespace minor {
namespace {

constexpr double kScanPeriod = 0.5;   // s (2 Hz, as long-range logs are)
constexpr double kMapInterval = 2.0;  // s of data between map updates (the node's default)

double vmHwmMb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0)
      return std::atof(line.c_str() + 6) / 1024.0;
  return 0.0;
}

struct Window {
  double map_update_s = 0.0;
  int updates = 0;
  size_t scans = 0;
  double wall = 0.0;
};

}  // namespace
}  // namespace minor

int main(int argc, char** argv) {
  using namespace minor;
  const size_t n = argc > 1 ? static_cast<size_t>(std::atol(argv[1])) : 5200;
  const int particles = argc > 2 ? std::atoi(argv[2]) : 12;
  const std::string mode = argc > 3 ? argv[3] : "loop";
  const bool loop_closure = mode != "noloop";
  const bool live = mode != "await";
  const double rate = argc > 4 ? std::atof(argv[4]) : 0.0;

  const RingCorridor ring;  // 390 m sides, a 50 m laser
  const SyntheticWorld world = ringWorld(ring);
  const auto gen0 = std::chrono::steady_clock::now();
  const RingDrive run = driveRing(ring, world, n, 0.3);
  std::printf(
      "building: %.0f m x %.0f m ring corridor, %zu walls; %zu scans of 180 beams to "
      "%.0f m, %.0f s of data (generated in %.1f s)\n",
      ring.side + ring.corridor + 2 * ring.room_depth,
      ring.side + ring.corridor + 2 * ring.room_depth, world.segments().size(), run.scans.size(),
      ring.range, run.scans.size() * kScanPeriod,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - gen0).count());
  if (rate > 0.0)
    std::printf("scans paced at %.1fx real time\n", rate);
  std::printf("mode: %s\n", mode.c_str());
  std::fflush(stdout);

  // The node's shipped settings for long-range lasers (config/long_range.yaml).
  SlamOptions o;
  o.particles = particles;
  o.threads = 0;
  o.scan.match_point_spacing = 0.05;
  o.scan.no_return_clear_range = 2.0;
  o.loop.min_travel = 10.0;
  o.loop.enabled = loop_closure;
  // As the node: gated scans tracked at once, scans held back (not waited for)
  // behind a late loop-closure result.
  Mapper mapper(o, live);
  MapRenderer renderer(o.resolution, RenderOptions());

  const size_t marks[3] = {run.scans.size() / 10, run.scans.size() / 2, run.scans.size()};
  int mark = 0;
  Window w;
  double next_map = kMapInterval;
  size_t total_cast = 0;  // scans cast by the renderer, new and moved
  const auto t0 = std::chrono::steady_clock::now();
  auto last = t0;
  std::printf(
      "| at | scans | data (s) | scans/s (window) | real time | map update (ms, mean of "
      "window) | render tiles | peak RSS (MB) |\n|---|---|---|---|---|---|---|---|\n");
  for (size_t i = 0; i < run.scans.size(); ++i) {
    const double stamp = kScanPeriod * i;
    if (rate > 0.0)
      std::this_thread::sleep_until(t0 + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                             std::chrono::duration<double>(stamp / rate)));
    ScanInput in{stamp, {}, run.odom[i]};
    convertScan(run.scans[i], LaserMount(), o.scan, &in.points);
    mapper.addScan(std::move(in));
    ++w.scans;
    if (stamp >= next_map) {
      next_map += kMapInterval;
      const auto m0 = std::chrono::steady_clock::now();
      total_cast += renderer.sync(mapper.filter().bestScans()).cast;
      renderer.image();  // the node lends this to the message: nothing else is copied
      w.map_update_s +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - m0).count();
      ++w.updates;
    }
    if (mark < 3 && i + 1 == marks[mark]) {
      const auto now = std::chrono::steady_clock::now();
      const double window_wall = std::chrono::duration<double>(now - last).count();
      const double total_wall = std::chrono::duration<double>(now - t0).count();
      std::printf("| %d %% | %zu | %.0f | %.0f | %.0fx | %.1f | %zu | %.1f |\n",
                  mark == 0   ? 10
                  : mark == 1 ? 50
                              : 100,
                  i + 1, stamp, w.scans / window_wall, stamp / total_wall,
                  1000.0 * w.map_update_s / std::max(1, w.updates), renderer.grid().tileCount(),
                  vmHwmMb());
      std::fflush(stdout);
      w = Window();
      last = now;
      ++mark;
    }
  }
  mapper.releaseHeldScans();  // the end of the data: what is held is taken now
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Distinct matching-grid tiles: shared ones are counted once.
  std::unordered_set<const Tile*> distinct;
  size_t tiles = 0;
  for (const Particle& p : mapper.filter().particles()) {
    tiles += p.map.tileCount();
    int gx0, gy0, gx1, gy1;
    if (p.map.bounds(&gx0, &gy0, &gx1, &gy1))
      for (int y = gy0; y <= gy1; y += kTileSize)
        for (int x = gx0; x <= gx1; x += kTileSize)
          if (const Tile* t = p.map.tile(x, y))
            distinct.insert(t);
  }
  const Pose2D truth_end = run.truth.back(), est_end = mapper.filter().bestPose();
  int x0, y0, x1, y1;
  renderer.grid().bounds(&x0, &y0, &x1, &y1);
  std::printf(
      "total: %.1f s wall for %.0f s of data (%.0fx real time), %zu filter updates, "
      "peak RSS %.1f MB\n",
      wall, kScanPeriod * run.scans.size(), kScanPeriod * run.scans.size() / wall,
      mapper.filter().scanCount(), vmHwmMb());
  const DenseMap& image = renderer.image();
  std::printf(
      "map %d x %d cells (%.0f m x %.0f m); render %zu tiles (%.1f MB) and the message's "
      "image %d x %d (%.1f MB); matching grids: %zu tiles in %d particles, %zu distinct "
      "(%.1f MB); end error %.2f m\n",
      x1 - x0 + 1, y1 - y0 + 1, (x1 - x0 + 1) * o.resolution, (y1 - y0 + 1) * o.resolution,
      renderer.grid().tileCount(), renderer.grid().bytes() / 1e6, image.width, image.height,
      image.occupancy.size() / 1e6, tiles, particles, distinct.size(),
      distinct.size() * sizeof(Tile) / 1e6,
      std::hypot(est_end.x - truth_end.x, est_end.y - truth_end.y));
  std::printf("render: %zu casts for %zu filter updates\n", total_cast,
              mapper.filter().scanCount());
  const LoopStats ls = mapper.loopStats();
  if (loop_closure)
    std::printf(
        "loop closure: %zu searches, %zu candidates, %zu accepted (%zu partial), %zu "
        "optimisations, %zu filter corrections (%zu scans written into their grids), %zu "
        "submaps built, %zu results later than loop_apply_delay\n",
        ls.searches, ls.candidates, ls.accepted, ls.partial, ls.optimizations, ls.corrections,
        mapper.loopRewrittenScans(), ls.submaps_built, mapper.loopLate());
  return 0;
}
