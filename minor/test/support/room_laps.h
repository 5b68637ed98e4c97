// A robot driving laps of a furnished room, as the mapper takes it: scans with
// noisy odometry and the true pose at each, all from a fixed seed, so that a
// test can feed the same run whole or in parts.
#pragma once

#include <cmath>
#include <vector>

#include "minor/laser_scan.h"
#include "minor/mapper.h"
#include "synthetic_world.h"

namespace minor {

struct RoomStep {
  ScanInput input;
  Pose2D truth;  // world frame
};

/// A 9 m x 7 m room with furniture.
inline SyntheticWorld lapRoom() {
  SyntheticWorld w;
  w.addPolygon({{-4.0, -3.0}, {5.0, -3.0}, {5.0, 4.0}, {-4.0, 4.0}});
  w.addBox(0.5, 0.5, 0.6, 0.4);
  w.addBox(-2.5, 2.5, 0.3, 0.3);
  w.addBox(3.5, -1.8, 0.4, 0.3);
  w.addSegment({-4.0, 1.0}, {-2.8, 1.0});
  return w;
}

/// `laps` laps of a 7 m x 5 m rectangle from (-3, -2), a scan every 5 cm or
/// 0.1 rad, 5 Hz; odometry 1 % long with a little noise.
inline std::vector<RoomStep> roomLaps(int laps, const ScanOptions& so, uint64_t seed = 5) {
  const SyntheticWorld w = lapRoom();
  Rng rng(seed);
  std::vector<RoomStep> steps;
  Pose2D truth(-3.0, -2.0, 0.0), odom;
  double stamp = 100.0;
  auto step = [&](const Pose2D& motion) {
    truth = truth.compose(motion);
    odom = odom.compose(Pose2D(motion.x * 1.01 + rng.normal(0.002), rng.normal(0.001),
                               motion.theta * 1.01 + rng.normal(0.002)));
    RoomStep s{{stamp += 0.2, {}, odom}, truth};
    convertScan(w.scan(truth, 360, -kPi, kPi / 180, 0.12, 8.0, 0.01, &rng), LaserMount(), so,
                &s.input.points);
    steps.push_back(std::move(s));
  };
  auto goTo = [&](double x, double y) {
    const double turn = normalizeAngle(std::atan2(y - truth.y, x - truth.x) - truth.theta);
    for (int k = 0; k < 10; ++k)
      step(Pose2D(0.0, 0.0, turn / 10));
    const double d = std::hypot(x - truth.x, y - truth.y);
    for (int k = 0; k < static_cast<int>(d / 0.05); ++k)
      step(Pose2D(0.05, 0.0, 0.0));
  };
  step(Pose2D());
  for (int lap = 0; lap < laps; ++lap) {
    goTo(4.0, -2.0);
    goTo(4.0, 3.0);
    goTo(-3.0, 3.0);
    goTo(-3.0, -2.0);
  }
  return steps;
}

/// Mapper options for these runs: a few particles, the node's clearing.
inline SlamOptions roomLapsOptions() {
  SlamOptions o;
  o.particles = 4;
  o.threads = 2;
  o.scan.match_point_spacing = 0.05;
  o.scan.no_return_clear_range = 2.0;
  o.loop.min_travel = 5.0;
  return o;
}

}  // namespace minor
