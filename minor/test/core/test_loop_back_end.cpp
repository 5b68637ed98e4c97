// The loop-closure back end: searches and optimisations as the Mapper drives them.
#include <gtest/gtest.h>

#include <cmath>

#include "loop_worlds.h"
#include "minor/loop_back_end.h"
#include "minor/mapper.h"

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
