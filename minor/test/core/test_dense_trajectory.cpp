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
