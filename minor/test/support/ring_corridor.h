// A square ring corridor with rooms on both sides, and a drive around it: the
// big building benchmark_building maps, and the smaller rings the loop-closure
// gtests map. Rooms vary in depth and have a pillar placed at random, so that
// no two look alike.
#pragma once

#include <algorithm>
#include <vector>

#include "minor/laser_scan.h"
#include "minor/pose2d.h"
#include "minor/rng.h"
#include "synthetic_world.h"

namespace minor {

struct RingCorridor {
  double side = 390.0;      // m, corridor centre line: a square ring
  double corridor = 3.0;    // m wide
  double room_depth = 6.0;  // m
  double room_width = 8.0;  // m, a door in each
  double door = 1.0;        // m
  double range = 50.0;      // m, the laser's
};

// One side of the ring, along +x from (0, 0) to (side, 0) in its own frame: the
// corridor walls with a door into a room every room_width on both sides.
inline void addRingSide(const RingCorridor& r, SyntheticWorld* w, const Pose2D& frame, Rng* rng) {
  auto seg = [&](double x0, double y0, double x1, double y1) {
    w->addSegment(frame.transform({x0, y0}), frame.transform({x1, y1}));
  };
  const double h = r.corridor / 2;
  for (double x = r.corridor; x + r.room_width <= r.side - r.corridor; x += r.room_width) {
    for (double side : {-1.0, 1.0}) {
      const double y = side * h, depth = r.room_depth * (0.7 + 0.6 * rng->uniform());
      const double door = x + 1.0 + (r.room_width - 2.0 - r.door) * rng->uniform();
      seg(x, y, door, y);  // corridor wall, with the door gap
      seg(door + r.door, y, x + r.room_width, y);
      seg(x, y, x, y + side * depth);  // the room
      seg(x, y + side * depth, x + r.room_width, y + side * depth);
      const double px = x + 1.5 + (r.room_width - 3.0) * rng->uniform();
      const double py = y + side * (1.0 + (depth - 2.0) * rng->uniform());
      const double q = 0.15 + 0.3 * rng->uniform();
      seg(px - q, py - q, px + q, py - q);
      seg(px + q, py - q, px + q, py + q);
      seg(px + q, py + q, px - q, py + q);
      seg(px - q, py + q, px - q, py - q);
    }
  }
}

inline SyntheticWorld ringWorld(const RingCorridor& r) {
  SyntheticWorld world;
  Rng layout(5);
  const Pose2D corners[4] = {Pose2D(0, 0, 0), Pose2D(r.side, 0, 0), Pose2D(r.side, r.side, 0),
                             Pose2D(0, r.side, 0)};
  for (int side = 0; side < 4; ++side)
    addRingSide(r, &world, Pose2D(corners[side].x, corners[side].y, side * kPi / 2), &layout);
  return world;
}

struct RingDrive {
  std::vector<LaserScan> scans;
  std::vector<Pose2D> odom, truth;
};

// Around the ring at `step` m per scan, turning on the spot at the corners;
// odometry 2 % long with jitter; a 180-degree laser of 180 beams. Only the
// walls near the laser are ray-cast.
inline RingDrive driveRing(const RingCorridor& r, const SyntheticWorld& world, size_t scans,
                           double step) {
  RingDrive run;
  Rng rng(17);
  Pose2D truth(0.0, 0.0, 0.0), odom;
  auto record = [&](const Pose2D& motion) {
    if (run.scans.size() >= scans)
      return;
    truth = truth.compose(motion);
    odom = odom.compose(Pose2D(motion.x * 1.02 + rng.normal(0.005), rng.normal(0.003),
                               motion.theta * 1.01 + rng.normal(0.003)));
    SyntheticWorld near;
    for (const auto& s : world.segments()) {
      const double lo_x = std::min(s.a.x, s.b.x), hi_x = std::max(s.a.x, s.b.x);
      const double lo_y = std::min(s.a.y, s.b.y), hi_y = std::max(s.a.y, s.b.y);
      if (lo_x < truth.x + r.range && hi_x > truth.x - r.range && lo_y < truth.y + r.range &&
          hi_y > truth.y - r.range)
        near.addSegment(s.a, s.b);
    }
    run.scans.push_back(near.scan(truth, 180, -kPi / 2, kPi / 180, 0.1, r.range, 0.01, &rng));
    run.odom.push_back(odom);
    run.truth.push_back(truth);
  };
  record(Pose2D());
  while (run.scans.size() < scans) {
    for (int side = 0; side < 4 && run.scans.size() < scans; ++side) {
      for (double d = 0.0; d < r.side - 1e-9; d += step)
        record(Pose2D(step, 0.0, 0.0));
      for (int k = 0; k < 8; ++k)  // 90 degrees in eight scans
        record(Pose2D(0.0, 0.0, kPi / 16));
    }
  }
  return run;
}

}  // namespace minor
