// Worlds and runs the loop-closure tests share: a furnished room, two identical
// rooms joined by a corridor, the scans the loop closer keeps, and a drive
// through the two rooms feeding a Mapper.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "minor/laser_scan.h"
#include "minor/mapper.h"
#include "minor/slam_options.h"
#include "minor/trajectory_map.h"
#include "synthetic_world.h"

namespace minor {

// A 9 m x 7 m furnished room (the gtests' house).
inline SyntheticWorld furnishedRoom(double ox = 0.0) {
  SyntheticWorld w;
  w.addPolygon({{ox - 4.0, -3.0}, {ox + 5.0, -3.0}, {ox + 5.0, 4.0}, {ox - 4.0, 4.0}});
  w.addBox(ox + 0.5, 0.5, 0.6, 0.4);
  w.addBox(ox - 2.5, 2.5, 0.3, 0.3);
  w.addBox(ox + 3.5, -1.8, 0.4, 0.3);
  w.addSegment({ox - 4.0, 1.0}, {ox - 2.8, 1.0});
  return w;
}

// The scan the loop closer keeps at `pose`: 360 beams all round, up to `range`.
inline std::shared_ptr<const CompactScan> keep(const SyntheticWorld& w, const Pose2D& pose,
                                               Rng* rng, double range = 8.0) {
  ScanPoints pts;
  ScanOptions so;
  so.no_return_clear_range = 1.0;
  EXPECT_EQ(convertScan(w.scan(pose, 360, -kPi, kPi / 180, 0.12, range, 0.01, rng), LaserMount(),
                        so, &pts),
            ScanStatus::kOk);
  return std::make_shared<const CompactScan>(compactScan(pts));
}

// Two identical rooms 16 m apart, joined by a corridor between their doors.
inline SyntheticWorld twoRooms() {
  SyntheticWorld w;
  for (double ox : {0.0, 16.0}) {
    w.addSegment({ox, 0.0}, {ox + 8.0, 0.0});
    w.addSegment({ox, 0.0}, {ox, 6.0});
    w.addSegment({ox, 6.0}, {ox + 8.0, 6.0});
    w.addSegment({ox + 8.0, 0.0}, {ox + 8.0, 2.5});  // the door is (2.5, 3.5) on x = ox + 8
    w.addSegment({ox + 8.0, 3.5}, {ox + 8.0, 6.0});
    w.addBox(ox + 2.0, 4.5, 0.3, 0.3);
    w.addBox(ox + 5.5, 1.5, 0.5, 0.2);
  }
  w.addSegment({8.0, 2.5}, {16.0, 2.5});
  w.addSegment({8.0, 3.5}, {16.0, 3.5});
  return w;
}

// A few particles, a 5 m loop travel: what the two-room runs below share.
inline SlamOptions twoRoomsOptions() {
  SlamOptions o;
  o.particles = 3;
  o.threads = 2;
  o.scan.match_point_spacing = 0.05;
  o.scan.no_return_clear_range = 2.0;
  o.loop.min_travel = 5.0;
  return o;
}

// Drives a loop around room A, along the corridor, and a loop around room B
// (twice, so that B closes its own loop), feeding a Mapper; returns it.
inline std::unique_ptr<Mapper> driveTwoRooms(const SlamOptions& o, bool live = false,
                                             Pose2D* map_to_odom_before_finish = nullptr) {
  const SyntheticWorld w = twoRooms();
  auto m = std::make_unique<Mapper>(o, live);
  Rng rng(9);
  Pose2D truth(1.5, 1.5, 0.0), odom;
  double stamp = 0.0;
  auto step = [&](const Pose2D& motion) {
    truth = truth.compose(motion);
    odom = odom.compose(Pose2D(motion.x * 1.01 + rng.normal(0.002), rng.normal(0.001),
                               motion.theta * 1.01 + rng.normal(0.002)));
    ScanInput in{stamp += 0.2, {}, odom};
    convertScan(w.scan(truth, 360, -kPi, kPi / 180, 0.12, 8.0, 0.01, &rng), LaserMount(), o.scan,
                &in.points);
    m->addScan(std::move(in));
  };
  auto goTo = [&](double x, double y) {
    const double turn = normalizeAngle(std::atan2(y - truth.y, x - truth.x) - truth.theta);
    for (int k = 0; k < 10; ++k)
      step(Pose2D(0.0, 0.0, turn / 10));
    const double d = std::hypot(x - truth.x, y - truth.y);
    for (int k = 0; k < static_cast<int>(d / 0.05); ++k)
      step(Pose2D(0.05, 0.0, 0.0));
  };
  for (double ox : {0.0, 16.0}) {
    for (int lap = 0; lap < (ox > 0 ? 2 : 1); ++lap) {
      goTo(ox + 6.5, 1.0);
      goTo(ox + 6.5, 5.0);
      goTo(ox + 1.0, 5.0);
      goTo(ox + 1.0, 1.0);
    }
    goTo(ox + 7.0, 3.0);
    if (ox == 0.0)
      goTo(17.5, 3.0);
  }
  if (map_to_odom_before_finish)
    *map_to_odom_before_finish = m->mapToOdom();
  m->finish();
  return m;
}

}  // namespace minor
