#include <gtest/gtest.h>

#include <cmath>

#include "minor/laser_scan.h"
#include "minor/map_update.h"
#include "minor/scan_matcher.h"
#include "minor/sensor_model.h"
#include "room_map.h"
#include "synthetic_world.h"

using namespace minor;

TEST(ScanMatcher, RecoversAKnownOffset) {
  const SyntheticWorld w = roomWorld();
  const Pose2D truth(0.2, 0.1, 0.3);
  const OccupancyGrid g = mapFrom(w, {truth, Pose2D(-1.0, 1.0, 0.0), Pose2D(2.0, -1.0, 2.0)});
  const ScanPoints pts = lds01Points(w, truth);
  const Pose2D start(truth.x + 0.15, truth.y - 0.10, truth.theta + 6.0 * kPi / 180);
  Rng rng(42);
  const MatchResult r = matchScan(g, pts.match, start, ScanMatcherOptions(), &rng);
  EXPECT_NEAR(r.pose.x, truth.x, 0.05);
  EXPECT_NEAR(r.pose.y, truth.y, 0.05);
  EXPECT_NEAR(normalizeAngle(r.pose.theta - truth.theta), 0.0, kPi / 180);
  EXPECT_GT(r.improvements, 0);
  EXPECT_LE(r.iterations, ScanMatcherOptions().max_iterations);
}

TEST(ScanMatcher, KeepsTheStartWhenNothingFits) {
  OccupancyGrid g(0.05);
  Rng rng(1);
  const MatchResult r = matchScan(g, {}, Pose2D(1, 2, 3), ScanMatcherOptions(), &rng);
  EXPECT_FALSE(r.fit.valid());
  EXPECT_EQ(r.pose.x, 1);
  EXPECT_EQ(r.iterations, 0);
}

TEST(ScanMatcher, NeverWorseThanTheStart) {
  const SyntheticWorld w = roomWorld();
  const OccupancyGrid g = mapFrom(w, {Pose2D()});
  const ScanPoints pts = lds01Points(w, Pose2D(0.5, 0.0, 0.0));
  for (uint64_t seed = 0; seed < 5; ++seed) {
    Rng rng(seed);
    const Pose2D start(0.4, 0.1, 0.05);
    const MatchResult r = matchScan(g, pts.match, start, ScanMatcherOptions(), &rng);
    EXPECT_LE(r.fit.value, scoreScan(g, pts.match, start).value);
  }
}

namespace {

// A straight corridor far longer than the LDS-01's range: a scan fixes the
// across-corridor offset and the heading, but not the position along it.
SyntheticWorld corridorWorld() {
  SyntheticWorld w;
  w.addPolygon({{-20.0, -0.8}, {20.0, -0.8}, {20.0, 0.8}, {-20.0, 0.8}});
  return w;
}

}  // namespace

TEST(ScanMatcher, PriorHoldsWhatTheScanCannotTell) {
  const SyntheticWorld w = corridorWorld();
  const Pose2D truth(0.0, 0.1, 0.05);
  const OccupancyGrid g = mapFrom(w, {Pose2D(-2.0, 0.0, 0.0), truth, Pose2D(2.0, 0.0, 0.0)});
  const ScanPoints pts = lds01Points(w, truth);
  MatchPrior prior;
  prior.mean = truth;  // odometry knows where along the corridor the robot is
  prior.sigma_xy = 0.1;
  prior.sigma_theta = 0.1;
  prior.fit_weight = static_cast<double>(pts.match.size()) / 7.0;
  for (uint64_t seed = 0; seed < 5; ++seed) {
    Rng rng(seed);
    const Pose2D start(truth.x + 0.25, truth.y - 0.08, truth.theta + 0.05);
    const MatchResult r = matchScan(g, pts.match, start, ScanMatcherOptions(), &rng, &prior);
    EXPECT_NEAR(r.pose.x, truth.x, 0.05) << "seed " << seed;  // from the prior
    EXPECT_NEAR(r.pose.y, truth.y, 0.03) << "seed " << seed;  // from the scan
    EXPECT_NEAR(normalizeAngle(r.pose.theta - truth.theta), 0.0, 0.03) << "seed " << seed;
    EXPECT_NEAR(r.cost, prior.fit_weight * r.fit.normalized() + prior.cost(r.pose), 1e-9);
  }
}

TEST(ScanMatcher, AClearFitOverridesAWrongPrediction) {
  // Odometry that reports the robot 0.3 m off (a slipping wheel, a sign error):
  // the scan's evidence wins over a prior that merely doubts it.
  const SyntheticWorld w = roomWorld();
  const Pose2D truth(0.2, 0.1, 0.3);
  const OccupancyGrid g = mapFrom(w, {truth, Pose2D(-1.0, 1.0, 0.0), Pose2D(2.0, -1.0, 2.0)});
  const ScanPoints pts = lds01Points(w, truth);
  MatchPrior prior;
  prior.mean = Pose2D(truth.x + 0.3, truth.y, truth.theta);
  prior.sigma_xy = 0.2;
  prior.sigma_theta = 0.1;
  prior.fit_weight = static_cast<double>(pts.match.size()) / 7.0;
  Rng rng(3);
  const MatchResult r = matchScan(g, pts.match, prior.mean, ScanMatcherOptions(), &rng, &prior);
  EXPECT_NEAR(r.pose.x, truth.x, 0.05);
  EXPECT_NEAR(r.pose.y, truth.y, 0.05);
  EXPECT_NEAR(normalizeAngle(r.pose.theta - truth.theta), 0.0, 2 * kPi / 180);
}

TEST(MatchPrior, CostIsHalfTheSquaredMahalanobisDistance) {
  MatchPrior prior;
  prior.mean = Pose2D(1.0, 2.0, kPi - 0.05);
  prior.sigma_xy = 0.5;
  prior.sigma_theta = 0.1;
  EXPECT_DOUBLE_EQ(prior.cost(prior.mean), 0.0);
  // 1 sigma in x, 1 in y, and 1 in theta across the +-pi seam.
  EXPECT_NEAR(prior.cost(Pose2D(1.5, 2.5, -kPi + 0.05)), 1.5, 1e-9);
}
