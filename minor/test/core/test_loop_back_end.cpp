// The loop-closure back end: searches and optimisations as the Mapper drives them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "loop_worlds.h"
#include "minor/loop_back_end.h"
#include "minor/mapper.h"
#include "ring_corridor.h"

using namespace minor;

// The live node's ~save_map finishes the run as slam_offline does: a last search
// and an optimisation of the whole graph, awaited. With no search during the run
// (so that nothing depends on when a live result came), the live and the offline
// runs end on the same closures, trajectory and map->odom, and map->odom moved
// with the correction.
TEST(LoopBackEnd, SavingALiveMapClosesTheLoopAsOfflineDoes) {
  SlamOptions o = twoRoomsOptions();
  o.loop.search_interval = 1000000;  // the final search only
  Pose2D live_before;
  const auto live = driveTwoRooms(o, true, &live_before);
  const auto offline = driveTwoRooms(o, false);
  const LoopStats ls = live->loopStats();
  EXPECT_EQ(ls.searches, 1u);
  ASSERT_GE(ls.accepted, 1u) << "the final search found nothing: the test shows nothing";
  EXPECT_GE(ls.corrections, 1u);
  EXPECT_EQ(ls.accepted, offline->loopStats().accepted);
  const auto a = live->filter().bestTrajectory(), b = offline->filter().bestTrajectory();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_DOUBLE_EQ(a[i].pose.x, b[i].pose.x) << "update " << i;
    EXPECT_DOUBLE_EQ(a[i].pose.y, b[i].pose.y) << "update " << i;
    EXPECT_DOUBLE_EQ(a[i].pose.theta, b[i].pose.theta) << "update " << i;
  }
  EXPECT_DOUBLE_EQ(live->mapToOdom().x, offline->mapToOdom().x);
  EXPECT_DOUBLE_EQ(live->mapToOdom().y, offline->mapToOdom().y);
  EXPECT_DOUBLE_EQ(live->mapToOdom().theta, offline->mapToOdom().theta);
  const Pose2D moved = live_before.between(live->mapToOdom());
  EXPECT_GT(std::hypot(moved.x, moved.y) + std::abs(moved.theta), 1e-4)
      << "map->odom did not follow the correction";
}

// A ring corridor driven once and a quarter around with odometry 2 % long,
// mapped live or offline; `result_delay` (s) makes every loop-closure result
// that much later.
std::unique_ptr<Mapper> mapRing(const SlamOptions& o, bool live, double result_delay) {
  RingCorridor ring;
  ring.side = 40.0;
  ring.range = 20.0;
  const SyntheticWorld world = ringWorld(ring);
  const RingDrive run = driveRing(ring, world, 700, 0.3);
  auto m = std::make_unique<Mapper>(o, live);
  m->delayLoopResults(result_delay);
  for (size_t i = 0; i < run.scans.size(); ++i) {
    ScanInput in{0.5 * static_cast<double>(i), {}, run.odom[i]};
    convertScan(run.scans[i], LaserMount(), o.scan, &in.points);
    m->addScan(std::move(in));
  }
  m->releaseHeldScans();
  return m;
}

SlamOptions ringOptions() {
  SlamOptions o;
  o.particles = 4;
  o.threads = 2;
  o.scan.match_point_spacing = 0.05;
  o.scan.no_return_clear_range = 2.0;
  o.loop.min_travel = 10.0;
  // Every optimisation corrects the filter, so that when it does matters.
  o.loop.min_correction_xy = 0.0;
  o.loop.min_correction_theta = 0.0;
  return o;
}

// A live run whose every loop-closure result comes late (a loaded machine)
// holds its scans back until the result has landed at the update it was due,
// so that it ends where the offline run, which awaits every result, ends: the
// same corrections, the same poses.
TEST(LoopBackEnd, ALateResultLandsAsAnAwaitedOne) {
  const SlamOptions o = ringOptions();
  const auto offline = mapRing(o, false, 0.0);
  const auto late = mapRing(o, true, 0.2);
  ASSERT_GE(late->loopLate(), 1u) << "no result came late: the test shows nothing";
  ASSERT_GE(offline->loopStats().corrections, 1u)
      << "no correction during the run: the test shows nothing";
  EXPECT_EQ(late->loopStats().corrections, offline->loopStats().corrections);
  EXPECT_EQ(late->heldScans(), 0u);
  const Pose2D a = late->filter().bestPose(), b = offline->filter().bestPose();
  EXPECT_LT(std::hypot(a.x - b.x, a.y - b.y), 0.05);
  EXPECT_LT(std::abs(normalizeAngle(a.theta - b.theta)), 0.01);
  const auto ta = late->filter().bestTrajectory(), tb = offline->filter().bestTrajectory();
  ASSERT_EQ(ta.size(), tb.size());
  double worst = 0.0;
  for (size_t i = 0; i < ta.size(); ++i)
    worst = std::max(worst, std::hypot(ta[i].pose.x - tb[i].pose.x, ta[i].pose.y - tb[i].pose.y));
  EXPECT_LT(worst, 0.05) << "the late run's history strays from the awaited one";
}
