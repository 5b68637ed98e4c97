// The Mapper: the travel gate, odometry faults, tracking and the trajectory.
#include <gtest/gtest.h>

#include <cmath>

#include "minor/map_renderer.h"
#include "minor/mapper.h"
#include "synthetic_world.h"

using namespace minor;

namespace {

SyntheticWorld room() {
  SyntheticWorld w;
  w.addPolygon({{-3.0, -2.0}, {5.0, -2.0}, {5.0, 3.0}, {-3.0, 3.0}});
  w.addBox(1.0, 0.5, 0.4, 0.3);
  return w;
}

SlamOptions options() {
  SlamOptions o;
  o.particles = 4;
  o.threads = 2;
  o.scan.match_point_spacing = 0.05;
  o.scan.no_return_clear_range = 2.0;  // as the node ships
  return o;
}

ScanInput input(const LaserScan& scan, double stamp, const std::optional<Pose2D>& odom,
                const ScanOptions& so) {
  ScanInput in{stamp, {}, odom};
  EXPECT_EQ(convertScan(scan, LaserMount(), so, &in.points), ScanStatus::kOk);
  return in;
}

size_t tiles(const Mapper& m) {
  size_t n = 0;
  for (const Particle& p : m.filter().particles())
    n += p.map.tileCount();
  return n;
}

}  // namespace

// One scan with beams at 1e5 m (range_max 1e9), then scans with hits at
// 1000 m, made the renderer allocate the bounding box and the grids a tile for
// every cell a kilometre-long ray crossed (std::bad_alloc).
TEST(Mapper, DistantHitsDoNotGrowTheMapWithoutBound) {
  const SyntheticWorld w = room();
  Mapper m(options());
  Rng rng(3);
  m.addScan(input(w.scan(Pose2D(), 360, -kPi, kPi / 180, 0.1, 10.0, 0.01, &rng), 1.0, Pose2D(),
                  m.options().scan));
  const size_t normal = tiles(m);
  LaserScan far;
  far.angle_min = -0.1;
  far.angle_increment = 0.05;
  far.angle_max = 0.05;
  far.range_min = 0.1;
  far.range_max = 1e9;
  far.ranges = {1e5f, 1e5f, 1e5f, 1e5f};
  m.addScan(input(far, 2.0, Pose2D(0.0, 0.0, 0.3), m.options().scan));
  LaserScan km = w.scan(Pose2D(), 360, -kPi, kPi / 180, 0.1, 2000.0);
  km.ranges.assign(km.ranges.size(), 1000.0f);
  for (int i = 0; i < 3; ++i)
    m.addScan(input(km, 3.0 + i, Pose2D(0.0, 0.0, 0.3 * (i + 2)), m.options().scan));
  // Hits beyond max_range (100 m) only clear no_return_clear_range: the map
  // grows by no more than a few tiles per particle.
  EXPECT_LT(tiles(m), normal + 4 * 10) << "tiles before: " << normal;
  const DenseMap rendered = renderMap(m.filter().bestScans(), 0.05);
  EXPECT_LT(static_cast<double>(rendered.width) * rendered.height, 1e6);
  EXPECT_TRUE(m.filter().initialized());
}

// An odometry jump of 1e5 m (or 1000 m) in one second crashed the node or
// grew its map to 29138 x 6246 cells. It is a fault now: the scan is dropped and
// odometry re-anchored, so the robot neither jumps nor maps at the far end.
TEST(Mapper, AnOdometryJumpIsNeitherMappedNorFollowed) {
  const SyntheticWorld w = room();
  for (double jump : {1000.0, 1e5}) {
    Mapper m(options());
    Rng rng(5);
    Pose2D truth;
    Pose2D odom_offset;
    for (int i = 0; i < 60; ++i) {
      if (i == 30)
        odom_offset = Pose2D(jump, -0.5 * jump, 1.0);  // the driver restarted elsewhere
      const Pose2D odom = odom_offset.compose(truth);
      const Mapper::Outcome out =
          m.addScan(input(w.scan(truth, 360, -kPi, kPi / 180, 0.1, 10.0, 0.01, &rng), 1.0 + 0.2 * i,
                          odom, m.options().scan));
      if (i == 30)
        EXPECT_EQ(out, Mapper::Outcome::kOdomJump) << jump;
      else
        EXPECT_NE(out, Mapper::Outcome::kOdomJump) << jump << " at " << i;
      truth = truth.compose(Pose2D(0.03, 0.0, 0.01));
    }
    // The filter followed the robot, not the jump (the map frame is the start).
    const Pose2D best = m.filter().bestPose();
    EXPECT_NEAR(best.x, truth.x, 0.15) << jump;
    EXPECT_NEAR(best.y, truth.y, 0.15) << jump;
    EXPECT_LT(tiles(m), 4u * 40u) << jump;
    // map->odom takes the raw (jumped) odometry to the filter's pose.
    const Pose2D raw = odom_offset.compose(truth.compose(Pose2D(-0.03, 0.0, -0.01)));
    const Pose2D via_tf = m.mapToOdom().compose(raw);
    EXPECT_NEAR(via_tf.x, best.x, 0.1) << jump;
    // Every scan but the faulty one has a pose, and they stay together.
    const auto traj = m.trajectory();
    EXPECT_EQ(traj.size(), 59u);
    for (size_t k = 1; k < traj.size(); ++k)
      EXPECT_LT(
          std::hypot(traj[k].pose.x - traj[k - 1].pose.x, traj[k].pose.y - traj[k - 1].pose.y), 0.3)
          << jump << " at " << k;
  }
}

// A robot standing still with tracking on kept every gated scan until the next
// update: an hour parked at 10 Hz would have held 36000 scans' points.
TEST(Mapper, AParkedRobotDoesNotPileUpGatedScans) {
  const SyntheticWorld w = room();
  Mapper m(options());
  Rng rng(7);
  const LaserScan s = w.scan(Pose2D(), 360, -kPi, kPi / 180, 0.1, 10.0, 0.01, &rng);
  for (int i = 0; i < 500; ++i) {
    m.addScan(input(s, 1.0 + 0.1 * i, Pose2D(), m.options().scan));
    EXPECT_LE(m.pendingTracks(), 64u);
  }
  EXPECT_EQ(m.filter().scanCount(), 1u);
  EXPECT_EQ(m.trajectory().size(), 500u);
}

// The filter is updated only once the odometry has moved minimum_travel_distance
// or turned minimum_travel_heading since the last update; the scans between
// are gated, and every scan has a pose in the trajectory, in order.
TEST(Mapper, TheTravelGateUpdatesOnlyAfterEnoughTravel) {
  const SyntheticWorld w = room();
  SlamOptions o = options();
  o.minimum_travel_distance = 0.2;
  o.minimum_travel_heading = 0.2;
  Mapper m(o);
  Rng rng(11);
  std::vector<Mapper::Outcome> outcomes;
  std::vector<double> stamps;
  Pose2D odom;
  for (int i = 0; i < 12; ++i) {
    // Six steps of 6 cm (an update after 24 cm), then six turns of 0.07 rad.
    if (i > 0)
      odom = odom.compose(i <= 6 ? Pose2D(0.06, 0.0, 0.0) : Pose2D(0.0, 0.0, 0.07));
    stamps.push_back(1.0 + 0.1 * i);
    outcomes.push_back(m.addScan(input(w.scan(odom, 360, -kPi, kPi / 180, 0.1, 10.0, 0.01, &rng),
                                       stamps.back(), odom, o.scan)));
  }
  using O = Mapper::Outcome;
  const std::vector<O> want = {O::kUpdated, O::kGated,   O::kGated, O::kGated,
                               O::kUpdated, O::kGated,   O::kGated, O::kGated,
                               O::kGated,   O::kUpdated, O::kGated, O::kGated};
  EXPECT_EQ(outcomes, want);
  EXPECT_EQ(m.filter().scanCount(), 3u);
  const std::vector<StampedPose> traj = m.trajectory();
  ASSERT_EQ(traj.size(), stamps.size());
  for (size_t i = 0; i < traj.size(); ++i)
    EXPECT_DOUBLE_EQ(traj[i].stamp, stamps[i]) << i;
}

// Without odometry (or with use_odom off) there is nothing to gate on: every
// scan updates the filter.
TEST(Mapper, WithoutOdometryEveryScanUpdates) {
  const SyntheticWorld w = room();
  SlamOptions o = options();
  o.use_odom = false;
  Mapper m(o);
  Rng rng(12);
  for (int i = 0; i < 5; ++i)
    EXPECT_EQ(m.addScan(input(w.scan(Pose2D(), 360, -kPi, kPi / 180, 0.1, 10.0, 0.01, &rng),
                              1.0 + i, Pose2D(), o.scan)),
              Mapper::Outcome::kUpdated)
        << i;
  EXPECT_EQ(m.filter().scanCount(), 5u);
}

// reset() forgets the map, the particles, the trajectory and the odometry: the
// next scan starts a new map, even one whose odometry is far away.
TEST(Mapper, ResetForgetsEverything) {
  const SyntheticWorld w = room();
  Mapper m(options());
  Rng rng(13);
  Pose2D odom;
  for (int i = 0; i < 10; ++i) {
    m.addScan(input(w.scan(odom, 360, -kPi, kPi / 180, 0.1, 10.0, 0.01, &rng), 1.0 + 0.1 * i, odom,
                    m.options().scan));
    odom = odom.compose(Pose2D(0.1, 0.0, 0.0));
  }
  ASSERT_TRUE(m.filter().initialized());
  m.reset();
  EXPECT_FALSE(m.filter().initialized());
  EXPECT_EQ(m.filter().scanCount(), 0u);
  EXPECT_TRUE(m.trajectory().empty());
  EXPECT_TRUE(m.loopClosures().empty());
  EXPECT_EQ(m.pendingTracks(), 0u);
  // Odometry 1 km away a second later is no jump after a reset.
  const Pose2D far(1000.0, 0.0, 0.0);
  EXPECT_EQ(m.addScan(input(w.scan(Pose2D(), 360, -kPi, kPi / 180, 0.1, 10.0, 0.01, &rng), 3.0, far,
                            m.options().scan)),
            Mapper::Outcome::kUpdated);
  EXPECT_EQ(m.trajectory().size(), 1u);
  EXPECT_NEAR(m.filter().bestPose().x, 0.0, 1e-9);  // the map frame is the first pose
}

// An odometry jump beyond what max_odom_speed allows is dropped: no update, no
// pose in the trajectory, the jump reported; the next scan goes on from it.
TEST(Mapper, AnOdometryJumpIsDroppedAndReported) {
  const SyntheticWorld w = room();
  SlamOptions o = options();
  o.max_odom_speed = 1.0;
  Mapper m(o);
  Rng rng(14);
  const LaserScan s = w.scan(Pose2D(), 360, -kPi, kPi / 180, 0.1, 10.0, 0.01, &rng);
  EXPECT_EQ(m.addScan(input(s, 1.0, Pose2D(), o.scan)), Mapper::Outcome::kUpdated);
  // 3 m in 0.1 s: beyond 1 m/s * 0.1 s plus the slack of half a metre.
  EXPECT_EQ(m.addScan(input(s, 1.1, Pose2D(3.0, 0.0, 0.0), o.scan)), Mapper::Outcome::kOdomJump);
  EXPECT_NEAR(m.lastOdomJump().x, 3.0, 1e-12);
  EXPECT_EQ(m.filter().scanCount(), 1u);
  // 0.5 m in 0.1 s from the jumped odometry is within the slack: mapped, from
  // where the robot stood.
  EXPECT_NE(m.addScan(input(s, 1.2, Pose2D(3.3, 0.0, 0.0), o.scan)), Mapper::Outcome::kOdomJump);
  EXPECT_EQ(m.trajectory().size(), 2u);
}
