// Localization in a fixed map: tracks a known path, corrects map->odom in small
// steps, notices a kidnap and lands back on the true pose.
#include <gtest/gtest.h>

#include <cmath>

#include "localization_world.h"
#include "minor/localizer.h"

namespace minor {

namespace {

LocalizerOptions testOptions() {
  LocalizerOptions o;
  o.particles = 6;
  o.threads = 2;
  o.minimum_travel_distance = 0.1;
  o.minimum_travel_heading = 0.1;
  return o;
}

// A loop around the middle box of the room, 5 cm per scan, as (x, y) corners.
std::vector<Pose2D> loopPath() {
  const std::vector<Point2D> corners = {{-1.5, -1.5}, {2.5, -1.0}, {2.5, 2.0}, {-1.2, 1.8}};
  std::vector<Pose2D> path;
  for (size_t c = 0; c < corners.size(); ++c) {
    const Point2D a = corners[c], b = corners[(c + 1) % corners.size()];
    const double heading = std::atan2(b.y - a.y, b.x - a.x);
    const int n = static_cast<int>(std::hypot(b.x - a.x, b.y - a.y) / 0.05);
    for (int k = 0; k < n; ++k)
      path.emplace_back(a.x + (b.x - a.x) * k / n, a.y + (b.y - a.y) * k / n, heading);
  }
  return path;
}

// Odometry that over-reads travel by 2 % and turn by 3 %, with noise.
struct DriftingOdometry {
  Pose2D odom{5.0, -3.0, 2.0};
  Pose2D last;
  bool started = false;
  Rng rng{17};
  Pose2D next(const Pose2D& truth) {
    if (started) {
      const Pose2D d = last.between(truth);
      odom = odom.compose(Pose2D(d.x * 1.02 + rng.normal(0.002), d.y + rng.normal(0.001),
                                 d.theta * 1.03 + rng.normal(0.002)));
    }
    started = true;
    last = truth;
    return odom;
  }
};

double distance(const Pose2D& a, const Pose2D& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

}  // namespace

TEST(Localizer, FindsItselfThenTracksAKnownPathWithSmoothCorrections) {
  const Room room = makeRooms(1);
  const OccupancyGrid map = mapFromTruth(room);
  Localizer loc(map, testOptions());
  DriftingOdometry odo;
  Rng rng(4);
  double stamp = 0.0, worst = 0.0, worst_step = 0.0;
  int relocalized = 0, with_pose = 0;
  std::optional<Pose2D> last_map_to_odom;
  const std::vector<Pose2D> path = loopPath();
  for (int lap = 0; lap < 2; ++lap)
    for (const Pose2D& truth : path) {
      const LocalizationUpdate u =
          loc.addScan(scanAt(room.world, truth, &rng), stamp += 0.1, odo.next(truth));
      relocalized += u.relocalized;
      if (!u.has_pose)
        continue;
      ++with_pose;
      EXPECT_EQ(u.state, LocalizerState::kTracking);
      worst = std::max(worst, distance(u.pose, truth));
      // What a navigation stack sees: map->odom composed with odometry.
      if (last_map_to_odom && !u.relocalized)
        worst_step = std::max(worst_step, distance(*last_map_to_odom, u.map_to_odom));
      last_map_to_odom = u.map_to_odom;
      EXPECT_GT(u.quality.match, 0.5);
      EXPECT_TRUE(u.quality.good);
      EXPECT_GT(u.covariance[0], 0.0);
      EXPECT_GT(u.covariance[4], 0.0);
    }
  EXPECT_EQ(relocalized, 1);  // the global search's place, verified
  // Verified within `still_searches` searches or `verify_travel`: the poses from then on.
  const double verify =
      std::min(testOptions().hypotheses.verify_travel,
               testOptions().search_travel * testOptions().hypotheses.still_searches);
  EXPECT_GE(with_pose, static_cast<int>(2 * path.size()) - static_cast<int>(verify / 0.05) - 2);
  EXPECT_LT(worst, 0.05);
  EXPECT_LE(worst_step, testOptions().max_correction_xy + 1e-9);
  EXPECT_EQ(loc.lostCount(), 0u);
}

TEST(Localizer, AGivenInitialPoseSeedsTheFilter) {
  const Room room = makeRooms(1);
  const OccupancyGrid map = mapFromTruth(room);
  Localizer loc(map, testOptions());
  Rng rng(8);
  const std::vector<Pose2D> path = loopPath();
  // 10 cm and 3 degrees off: the filter pulls it in.
  loc.setInitialPose(Pose2D(path[0].x + 0.1, path[0].y - 0.05, path[0].theta + 0.05));
  DriftingOdometry odo;
  double stamp = 0.0;
  LocalizationUpdate u;
  for (size_t k = 0; k < 60; ++k)
    u = loc.addScan(scanAt(room.world, path[k], &rng), stamp += 0.1, odo.next(path[k]));
  EXPECT_EQ(loc.globalSearches(), 0u);
  EXPECT_EQ(u.state, LocalizerState::kTracking);
  EXPECT_LT(distance(u.pose, path[59]), 0.05);
}

TEST(Localizer, AKidnappedRobotIsLostThenFoundAgain) {
  const Room room = makeRooms(1);
  const OccupancyGrid map = mapFromTruth(room);
  Localizer loc(map, testOptions());
  DriftingOdometry odo;
  Rng rng(6);
  double stamp = 0.0;
  const std::vector<Pose2D> path = loopPath();
  const size_t kidnap = 80;
  size_t lost_at = 0, found_at = 0;
  for (size_t k = 0; k < path.size(); ++k) {
    // At `kidnap` the robot is carried half-way round the loop; odometry sees nothing.
    const Pose2D truth = path[k < kidnap ? k : (k + path.size() / 2) % path.size()];
    const Pose2D odom = odo.next(k == kidnap ? odo.last : truth);
    if (k == kidnap)
      odo.last = truth;
    const LocalizationUpdate u = loc.addScan(scanAt(room.world, truth, &rng), stamp += 0.1, odom);
    if (getenv("LOC_DEBUG"))
      printf("%zu state %s match %.2f spread %.3f err %.3f searched %d %s\n", k, toString(u.state),
             u.quality.match, u.quality.spread_xy, distance(u.pose, truth), u.searched,
             u.searched ? toString(u.search.status) : "");
    if (getenv("LOC_DEBUG") && u.searched)
      printf("  score %.3f points %d scans %d\n", u.search.score, u.search.points, u.search.scans);
    if (u.became_lost && !lost_at)
      lost_at = k;
    if (lost_at && u.relocalized && !found_at) {
      found_at = k;
      EXPECT_LT(distance(u.pose, truth), 0.05) << "re-seeded at the wrong place";
      EXPECT_LT(std::abs(normalizeAngle(u.pose.theta - truth.theta)), 0.03);
    }
    if (k > static_cast<size_t>(testOptions().hypotheses.verify_travel / 0.05) + 1 && k < kidnap) {
      EXPECT_EQ(u.state, LocalizerState::kTracking) << k;
    }
    if (found_at && k > found_at + 5) {
      EXPECT_LT(distance(u.pose, truth), 0.05) << k;
    }
  }
  ASSERT_GT(lost_at, kidnap) << "the kidnap went unnoticed";
  ASSERT_GT(found_at, lost_at) << "never found again";
  EXPECT_EQ(loc.lostCount(), 1u);
  EXPECT_EQ(loc.relocalizations(), 1u);
}

TEST(Localizer, InTwoIdenticalRoomsItKeepsSearchingAndNeverGuesses) {
  const Room rooms = makeRooms(2);
  const OccupancyGrid map = mapFromTruth(rooms);
  Localizer loc(map, testOptions());
  Rng rng(9);
  DriftingOdometry odo;
  double stamp = 0.0;
  int ambiguous = 0;
  for (const Pose2D& p : loopPath()) {
    const Pose2D truth(p.x + 12.0, p.y, p.theta);
    const LocalizationUpdate u =
        loc.addScan(scanAt(rooms.world, truth, &rng), stamp += 0.1, odo.next(truth));
    EXPECT_FALSE(u.has_pose);
    EXPECT_EQ(u.state, LocalizerState::kSearching);
    // Ambiguous, or (the odometry-joined scans blurred by its drift) no match:
    // never a pose.
    if (u.searched) {
      EXPECT_NE(u.search.status, GlobalResult::Status::kFound);
      ambiguous += u.search.status == GlobalResult::Status::kAmbiguous;
    }
  }
  EXPECT_GT(loc.globalSearches(), 5u);
  EXPECT_GT(ambiguous, 0);
}

}  // namespace minor
