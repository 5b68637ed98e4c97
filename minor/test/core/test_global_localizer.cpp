// The whole-map search: finds the true pose from anywhere in a room it knows,
// and says "ambiguous" in one of two identical rooms instead of guessing.
#include <gtest/gtest.h>

#include <cmath>

#include "localization_world.h"
#include "minor/global_localizer.h"

namespace minor {

namespace {

Pose2D randomFreePose(const Room& room, Rng* rng, double x0, double x1) {
  for (;;) {
    const Pose2D p(x0 + rng->uniform() * (x1 - x0), -3.0 + rng->uniform() * 7.0,
                   rng->uniform() * 2.0 * kPi - kPi);
    if (room.free(p.x, p.y))
      return p;
  }
}

}  // namespace

TEST(GlobalLocalizer, FindsTheTruePoseFromTwentyRandomStarts) {
  const Room room = makeRooms(1);
  const OccupancyGrid map = mapFromTruth(room);
  GlobalLocalizerOptions o;
  Rng rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose2D truth = randomFreePose(room, &rng, -4.0, 5.0);
    GlobalLocalizer g(map, o);
    // Odometry has its own origin: the answer must not depend on it.
    g.addScan(scanAt(room.world, truth, &rng).hits, Pose2D(3.0, -1.0, 0.4));
    const GlobalResult r = g.search();
    ASSERT_EQ(r.status, GlobalResult::Status::kFound)
        << "start " << trial << " at " << truth.x << ", " << truth.y << ", " << truth.theta << ": "
        << toString(r.status) << " (score " << r.score << ", second " << r.second_score << " at "
        << r.second.x << ", " << r.second.y << ", " << r.second.theta << "; best at " << r.pose.x
        << ", " << r.pose.y << ", " << r.pose.theta << ")";
    EXPECT_LT(std::hypot(r.pose.x - truth.x, r.pose.y - truth.y), 0.05) << "start " << trial;
    EXPECT_LT(std::abs(normalizeAngle(r.pose.theta - truth.theta)), 0.03) << "start " << trial;
  }
}

TEST(GlobalLocalizer, JoinsScansByOdometry) {
  const Room room = makeRooms(1);
  const OccupancyGrid map = mapFromTruth(room);
  GlobalLocalizer g(map, GlobalLocalizerOptions());
  Rng rng(5);
  Pose2D truth(-2.0, -1.5, 0.3), odom(10.0, 10.0, 1.0);
  for (int k = 0; k < 8; ++k) {
    g.addScan(scanAt(room.world, truth, &rng).hits, odom);
    truth = truth.compose(Pose2D(0.3, 0.0, 0.05));
    odom = odom.compose(Pose2D(0.3, 0.0, 0.05));
  }
  EXPECT_GT(g.scanCount(), 1);
  const GlobalResult r = g.search();
  ASSERT_EQ(r.status, GlobalResult::Status::kFound) << toString(r.status);
  // The answer is the newest scan's pose.
  const Pose2D newest = truth.compose(Pose2D(0.3, 0.0, 0.05).inverse());
  EXPECT_LT(std::hypot(r.pose.x - newest.x, r.pose.y - newest.y), 0.05);
}

TEST(GlobalLocalizer, TwoIdenticalRoomsAreAmbiguousWhereverTheRobotGoesInOne) {
  const Room rooms = makeRooms(2);
  const OccupancyGrid map = mapFromTruth(rooms);
  Rng rng(7);
  // Anywhere in the second room: both rooms fit equally well, neither is taken.
  for (int trial = 0; trial < 6; ++trial) {
    const Pose2D truth = randomFreePose(rooms, &rng, 8.0, 17.0);
    GlobalLocalizer g(map, GlobalLocalizerOptions());
    g.addScan(scanAt(rooms.world, truth, &rng).hits, Pose2D());
    const GlobalResult r = g.search();
    ASSERT_EQ(r.status, GlobalResult::Status::kAmbiguous)
        << "at " << truth.x << ", " << truth.y << ": " << toString(r.status);
    // The two candidates are the two rooms' copies of the true pose.
    SCOPED_TRACE(::testing::Message()
                 << "best " << r.pose.x << ", " << r.pose.y << " (" << r.score << "), second "
                 << r.second.x << ", " << r.second.y << " (" << r.second_score << ")");
    EXPECT_NEAR(std::abs(r.pose.x - r.second.x), 12.0, 0.3);
    EXPECT_NEAR(r.pose.y, r.second.y, 0.3);
  }
  // Moving about the room, with every scan joined by odometry: still ambiguous
  // at every search.
  GlobalLocalizer g(map, GlobalLocalizerOptions());
  Pose2D truth(12.0 - 3.3, -2.0, 0.0), odom(1.0, 2.0, -0.5);
  for (int k = 0; k < 14; ++k) {
    const Pose2D step = k == 8 ? Pose2D(0.0, 0.0, 1.4) : Pose2D(0.3, 0.0, 0.0);
    truth = truth.compose(step);
    odom = odom.compose(step);
    ASSERT_TRUE(rooms.free(truth.x, truth.y, 0.2)) << k;
    g.addScan(scanAt(rooms.world, truth, &rng).hits, odom);
    const GlobalResult r = g.search();
    ASSERT_EQ(r.status, GlobalResult::Status::kAmbiguous)
        << "step " << k << " with " << r.scans << " scans: " << toString(r.status) << " (score "
        << r.score << " at " << r.pose.x << ", " << r.pose.y << ")";
  }
}

TEST(GlobalLocalizer, NoScanNoAnswer) {
  const Room room = makeRooms(1);
  const OccupancyGrid map = mapFromTruth(room, 1.0);
  GlobalLocalizer g(map, GlobalLocalizerOptions());
  EXPECT_EQ(g.search().status, GlobalResult::Status::kNoData);
  g.addScan({}, Pose2D());
  EXPECT_EQ(g.search().status, GlobalResult::Status::kNoData);
}

TEST(GlobalLocalizer, AScanOfAnotherPlaceMatchesNothing) {
  const Room room = makeRooms(1);
  const OccupancyGrid map = mapFromTruth(room);
  // A long empty corridor 2 m wide: nothing like the room.
  SyntheticWorld corridor;
  corridor.addSegment({-20.0, -1.0}, {20.0, -1.0});
  corridor.addSegment({-20.0, 1.0}, {20.0, 1.0});
  GlobalLocalizer g(map, GlobalLocalizerOptions());
  Rng rng(2);
  g.addScan(scanAt(corridor, Pose2D(0.0, 0.0, 0.0), &rng).hits, Pose2D());
  EXPECT_NE(g.search().status, GlobalResult::Status::kFound);
}

}  // namespace minor
