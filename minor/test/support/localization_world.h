// Worlds and maps for the localization tests: a grid mapped from ground-truth
// poses of a synthetic world (what a good mapping run would have saved), and
// scans converted the way the node converts them.
#pragma once

#include <cmath>
#include <vector>

#include "minor/laser_scan.h"
#include "minor/map_update.h"
#include "minor/occupancy_grid.h"
#include "minor/rng.h"
#include "synthetic_world.h"

namespace minor {

/// A 360-beam, 8 m scan of `w` from `pose`, in the base frame.
inline ScanPoints scanAt(const SyntheticWorld& w, const Pose2D& pose, Rng* rng,
                         double sigma = 0.01) {
  ScanOptions so;
  so.no_return_clear_range = 1.0;
  so.match_point_spacing = 0.05;
  ScanPoints pts;
  convertScan(w.scan(pose, 360, -kPi, kPi / 180, 0.12, 8.0, sigma, rng), LaserMount(), so, &pts);
  return pts;
}

/// True when a robot at (x, y) is at least `clearance` from every wall of `w`.
inline bool clearOfWalls(const SyntheticWorld& w, double x, double y, double clearance) {
  for (int k = 0; k < 16; ++k)
    if (w.castRay({x, y}, k * kPi / 8) < clearance)
      return false;
  return true;
}

/// A 9 m x 7 m room with three boxes and a stub of wall, none of it symmetric,, its corner at (ox -
/// 4, -3).
struct Room {
  SyntheticWorld world;
  struct Box {
    double cx, cy, hw, hh;
  };
  std::vector<Box> boxes;
  double x0, y0, x1, y1;  // the inside

  void add(double ox) {
    world.addPolygon({{ox - 4.0, -3.0}, {ox + 5.0, -3.0}, {ox + 5.0, 4.0}, {ox - 4.0, 4.0}});
    // Placed so that no turn of the room maps it onto itself.
    for (const Box& b : {Box{ox + 1.2, 0.9, 0.6, 0.4}, Box{ox - 2.5, 2.5, 0.3, 0.3},
                         Box{ox + 2.6, -2.0, 0.4, 0.3}}) {
      world.addBox(b.cx, b.cy, b.hw, b.hh);
      boxes.push_back(b);
    }
    world.addSegment({ox - 4.0, 1.0}, {ox - 2.8, 1.0});
  }
  /// Inside a room, `clearance` from its walls and boxes.
  bool free(double x, double y, double clearance = 0.4) const {
    for (const Box& b : boxes)
      if (std::abs(x - b.cx) < b.hw + clearance && std::abs(y - b.cy) < b.hh + clearance)
        return false;
    return clearOfWalls(world, x, y, clearance) && inside(x, y);
  }
  std::vector<double> origins;
  bool inside(double x, double y) const {
    for (double ox : origins)
      if (x > ox - 4.0 && x < ox + 5.0 && y > -3.0 && y < 4.0)
        return true;
    return false;
  }
};

/// One room at ox = 0, or two identical ones side by side (not joined).
inline Room makeRooms(int count, double spacing = 12.0) {
  Room r;
  for (int i = 0; i < count; ++i) {
    r.add(i * spacing);
    r.origins.push_back(i * spacing);
  }
  return r;
}

/// The grid mapped from scans at every `step` metres of the rooms' free space,
/// at the true poses: the map a good mapping run would have saved.
inline OccupancyGrid mapFromTruth(const Room& room, double step = 0.5, double resolution = 0.05) {
  OccupancyGrid grid(resolution);
  Rng rng(3);
  MapUpdateOptions mo;
  mo.quality = 0.3;  // walls as dark as a long run's after a few passes
  for (int pass = 0; pass < 4; ++pass)
    for (double ox : room.origins)
      for (double y = -2.75; y < 4.0; y += step)
        for (double x = ox - 3.75; x < ox + 5.0; x += step) {
          if (!room.free(x, y, 0.25))
            continue;
          const Pose2D p(x, y, rng.uniform() * 2.0 * kPi - kPi);
          updateMap(scanAt(room.world, p, &rng), p, mo, &grid);
        }
  return grid;
}

}  // namespace minor
