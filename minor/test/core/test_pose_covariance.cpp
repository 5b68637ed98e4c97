// weightedCovariance: the spread of weighted poses about their mean, the heading
// taken on the circle.
#include <gtest/gtest.h>

#include <cmath>

#include "minor/pose_covariance.h"

using namespace minor;

TEST(PoseCovariance, TwoPosesEquallyWeightedSpreadByHalfTheirDistanceSquared) {
  const auto c = weightedCovariance({{1.0, 0.0, 0.1}, {-1.0, 0.0, -0.1}}, {0.5, 0.5});
  EXPECT_NEAR(c[0], 1.0, 1e-12);   // x: ±1 m about 0
  EXPECT_NEAR(c[4], 0.0, 1e-12);   // y: none
  EXPECT_NEAR(c[8], 0.01, 1e-12);  // heading: ±0.1 rad
  EXPECT_NEAR(c[2], 0.1, 1e-12);   // x and heading move together
  EXPECT_NEAR(c[6], c[2], 1e-15);  // symmetric
  const auto one = weightedCovariance({{3.0, 4.0, 1.0}}, {1.0});
  for (double v : one)
    EXPECT_NEAR(v, 0.0, 1e-12);  // a single pose has no spread
}

TEST(PoseCovariance, HeadingsEitherSideOfPiAreClose) {
  const auto c = weightedCovariance({{0, 0, M_PI - 0.05}, {0, 0, -M_PI + 0.05}}, {0.5, 0.5});
  EXPECT_NEAR(c[8], 0.05 * 0.05, 1e-9);  // not (π - 0.05)²
}

TEST(PoseCovariance, WeightsPullTheMeanTowardsTheHeavierPose) {
  const auto c = weightedCovariance({{0, 0, 0}, {2.0, 0, 0}}, {0.75, 0.25});
  // Mean at 0.5: 0.75·0.5² + 0.25·1.5² = 0.75.
  EXPECT_NEAR(c[0], 0.75, 1e-12);
}
