#include <gtest/gtest.h>

#include <cmath>

#include "minor/dense_trajectory.h"

using namespace minor;

namespace {

void expectPose(const Pose2D& p, double x, double y, double theta) {
  EXPECT_NEAR(p.x, x, 1e-9);
  EXPECT_NEAR(p.y, y, 1e-9);
  EXPECT_NEAR(normalizeAngle(p.theta - theta), 0.0, 1e-9);
}

}  // namespace

TEST(DenseTrajectory, BendsOdometryToMeetTheNextUpdate) {
  // Odometry drives 1 m along x in four scans; the filter processed the first
  // and the last and found the robot 0.2 m further and 0.1 m to the left.
  std::vector<ScanStamp> scans;
  for (int k = 0; k <= 4; ++k)
    scans.push_back({10.0 + k, Pose2D(0.25 * k, 0.0, 0.0)});
  const std::vector<StampedPose> history = {{10.0, Pose2D(5.0, 5.0, 0.0)},
                                            {14.0, Pose2D(6.2, 5.1, 0.0)}};
  const auto out = denseTrajectory(scans, history);
  ASSERT_EQ(out.size(), 5u);
  expectPose(out[0].pose, 5.0, 5.0, 0.0);
  expectPose(out[4].pose, 6.2, 5.1, 0.0);
  // Halfway along the path: odometry's 0.5 m plus half the correction.
  expectPose(out[2].pose, 5.6, 5.05, 0.0);
  EXPECT_DOUBLE_EQ(out[1].stamp, 11.0);
  expectPose(out[1].pose, 5.3, 5.025, 0.0);
}

TEST(DenseTrajectory, TurnOnTheSpotSpreadsByHeading) {
  std::vector<ScanStamp> scans = {
      {0.0, Pose2D(0, 0, 0.0)}, {1.0, Pose2D(0, 0, 0.5)}, {2.0, Pose2D(0, 0, 1.0)}};
  // The filter found the turn 0.2 rad larger than odometry did.
  const std::vector<StampedPose> history = {{0.0, Pose2D(1, 1, 0.0)}, {2.0, Pose2D(1, 1, 1.2)}};
  const auto out = denseTrajectory(scans, history);
  ASSERT_EQ(out.size(), 3u);
  expectPose(out[1].pose, 1.0, 1.0, 0.6);
}

TEST(DenseTrajectory, CarriesOdometryForwardAfterTheLastUpdateAndSkipsBeforeTheFirst) {
  std::vector<ScanStamp> scans = {{0.0, Pose2D(0, 0, 0)},
                                  {1.0, Pose2D(1, 0, 0)},
                                  {2.0, Pose2D(2, 0, kPi / 2)},
                                  {3.0, Pose2D(2, 1, kPi / 2)}};
  const std::vector<StampedPose> history = {{1.0, Pose2D(0, 0, kPi / 2)}};
  const auto out = denseTrajectory(scans, history);
  ASSERT_EQ(out.size(), 3u);  // none before the first processed scan
  EXPECT_DOUBLE_EQ(out[0].stamp, 1.0);
  expectPose(out[1].pose, 0.0, 1.0, kPi);
  expectPose(out[2].pose, -1.0, 1.0, kPi);
}

TEST(DenseTrajectory, WithoutOdometryHoldsTheLastPose) {
  std::vector<ScanStamp> scans = {{0.0, std::nullopt}, {1.0, std::nullopt}, {2.0, std::nullopt}};
  const std::vector<StampedPose> history = {{0.0, Pose2D(1, 2, 3)}, {2.0, Pose2D(2, 2, 3)}};
  const auto out = denseTrajectory(scans, history);
  ASSERT_EQ(out.size(), 3u);
  expectPose(out[1].pose, 1.0, 2.0, 3.0);
  expectPose(out[2].pose, 2.0, 2.0, 3.0);
}

TEST(DenseTrajectory, TrackedMatchesReplaceOdometryBetweenUpdates) {
  // Odometry: 0.1 m per scan along x. Scans 0 and 3 updated the filter; scan 1
  // was tracked 0.15 m ahead and 0.01 m left of the best pose at scan 0, scan
  // 2 was skipped without a match, scan 4 was tracked too (from scan 3).
  std::vector<ScanStamp> scans;
  for (int k = 0; k <= 4; ++k)
    scans.push_back({20.0 + k, Pose2D(0.1 * k, 0.0, 0.0)});
  for (int k : {0, 3})
    scans[k].updated = true;
  const std::vector<TrackedMotion> tracked = {{21.0, Pose2D(0.15, 0.01, 0.02)},
                                              {24.0, Pose2D(0.12, 0.0, 0.0)}};
  std::vector<ScanStamp> spliced = scans;
  spliceTracked(tracked, &spliced);
  expectPose(*spliced[0].odom, 0.0, 0.0, 0.0);
  expectPose(*spliced[1].odom, 0.15, 0.01, 0.02);
  // Scan 2: odometry's 0.1 m on from scan 1, in scan 1's tracked heading.
  const Pose2D two = Pose2D(0.15, 0.01, 0.02).compose(Pose2D(0.1, 0.0, 0.0));
  expectPose(*spliced[2].odom, two.x, two.y, two.theta);
  const Pose2D three = two.compose(Pose2D(0.1, 0.0, 0.0));
  expectPose(*spliced[3].odom, three.x, three.y, three.theta);
  const Pose2D four = three.compose(Pose2D(0.12, 0.0, 0.0));
  expectPose(*spliced[4].odom, four.x, four.y, four.theta);

  // The dense trajectory follows the match: at scan 1 the best pose at scan 0
  // moved by the tracked motion, bent by a third of the correction at scan 3,
  // which is nothing when the filter agrees with the spliced path.
  const Pose2D start(2.0, 1.0, 0.5);
  const std::vector<StampedPose> history = {{20.0, start}, {23.0, start.compose(three)}};
  const auto out = denseTrajectory(spliced, history);
  ASSERT_EQ(out.size(), 5u);
  const Pose2D at1 = start.compose(Pose2D(0.15, 0.01, 0.02));
  expectPose(out[1].pose, at1.x, at1.y, at1.theta);
  const Pose2D at4 = start.compose(four);
  expectPose(out[4].pose, at4.x, at4.y, at4.theta);
}

TEST(DenseTrajectory, SpliceIgnoresMatchesItCannotPlace) {
  // A match for an update scan, one before the first update and one for a scan
  // without odometry are left out; the odometry chain goes on unchanged.
  std::vector<ScanStamp> scans = {{1.0, Pose2D(0.0, 0.0, 0.0)},
                                  {2.0, Pose2D(0.1, 0.0, 0.0)},
                                  {3.0, std::nullopt},
                                  {4.0, Pose2D(0.3, 0.0, 0.0)}};
  scans[1].updated = scans[3].updated = true;
  const std::vector<TrackedMotion> tracked = {
      {1.0, Pose2D(9, 9, 0)}, {2.0, Pose2D(9, 9, 0)}, {3.0, Pose2D(9, 9, 0)}};
  spliceTracked(tracked, &scans);
  expectPose(*scans[0].odom, 0.0, 0.0, 0.0);
  expectPose(*scans[1].odom, 0.1, 0.0, 0.0);
  EXPECT_FALSE(scans[2].odom);
  expectPose(*scans[3].odom, 0.3, 0.0, 0.0);
}
