// The odometry motion model: noise that grows with the motion, around it.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "minor/motion_model.h"
#include "minor/rng.h"

using namespace minor;

namespace {

struct Spread {
  double mean_x = 0, mean_y = 0, mean_theta = 0;
  double sd_along = 0, sd_theta = 0;
};

// `n` draws of `delta` from `start`: their mean and spread in the start's frame.
Spread sample(const Pose2D& start, const Pose2D& delta, const MotionNoise& noise, int n,
              uint64_t seed = 1) {
  Rng rng(seed);
  std::vector<Pose2D> rel;
  for (int i = 0; i < n; ++i)
    rel.push_back(start.between(sampleMotion(start, delta, noise, &rng)));
  Spread s;
  for (const Pose2D& p : rel) {
    s.mean_x += p.x / n;
    s.mean_y += p.y / n;
    s.mean_theta += normalizeAngle(p.theta - delta.theta) / n;
  }
  s.mean_theta += delta.theta;
  for (const Pose2D& p : rel) {
    s.sd_along += (p.x - s.mean_x) * (p.x - s.mean_x) / n;
    s.sd_theta += std::pow(normalizeAngle(p.theta - s.mean_theta), 2) / n;
  }
  s.sd_along = std::sqrt(s.sd_along);
  s.sd_theta = std::sqrt(s.sd_theta);
  return s;
}

MotionNoise noNoise() {
  MotionNoise n;
  n.rot_from_rot = n.rot_from_trans = n.trans_from_trans = n.trans_from_rot = 0.0;
  return n;
}

}  // namespace

// Without noise the sample is the odometry, forwards, backwards and turning.
TEST(MotionModel, ZeroNoiseAppliesTheOdometryExactly) {
  const Pose2D start(1.0, -2.0, 0.7);
  Rng rng(3);
  for (const Pose2D& d : {Pose2D(0.3, 0.0, 0.0), Pose2D(-0.2, 0.05, 0.1), Pose2D(0.0, 0.0, -1.2),
                          Pose2D(0.4, -0.3, 2.5)}) {
    const Pose2D want = start.compose(d);
    const Pose2D got = sampleMotion(start, d, noNoise(), &rng);
    EXPECT_NEAR(got.x, want.x, 1e-12);
    EXPECT_NEAR(got.y, want.y, 1e-12);
    EXPECT_NEAR(normalizeAngle(got.theta - want.theta), 0.0, 1e-12);
  }
}

// A robot at rest stays put, whatever the noise, and draws nothing.
TEST(MotionModel, NoMotionIsTheIdentityEvenWithNoise) {
  const Pose2D start(1.0, -2.0, 0.7);
  Rng rng(3), untouched(3);
  const Pose2D got = sampleMotion(start, Pose2D(), MotionNoise(), &rng);
  EXPECT_EQ(got.x, start.x);
  EXPECT_EQ(got.y, start.y);
  EXPECT_EQ(got.theta, start.theta);
  EXPECT_EQ(rng.next(), untouched.next());
}

// The translation's spread grows with the distance (trans_from_trans), the
// heading's with the turn (rot_from_rot): ten times the motion, about ten times
// the spread.
TEST(MotionModel, TheSpreadGrowsWithTheMotion) {
  const MotionNoise noise;
  const Spread short_step = sample(Pose2D(), Pose2D(0.1, 0.0, 0.0), noise, 20000);
  const Spread long_step = sample(Pose2D(), Pose2D(1.0, 0.0, 0.0), noise, 20000);
  EXPECT_NEAR(long_step.sd_along / short_step.sd_along, 10.0, 1.0);
  EXPECT_NEAR(long_step.sd_along, std::sqrt(noise.trans_from_trans) * 1.0, 0.03);
  const Spread small_turn = sample(Pose2D(), Pose2D(0.0, 0.0, 0.1), noise, 20000);
  const Spread big_turn = sample(Pose2D(), Pose2D(0.0, 0.0, 1.0), noise, 20000);
  EXPECT_NEAR(big_turn.sd_theta / small_turn.sd_theta, 10.0, 1.0);
  EXPECT_NEAR(big_turn.sd_theta, std::sqrt(noise.rot_from_rot) * 1.0, 0.03);
}

// Driving backwards is as noisy as driving forwards, not a half turn of noise.
TEST(MotionModel, ReversingIsNoNoisierThanDrivingForwards) {
  const MotionNoise noise;
  const Spread forwards = sample(Pose2D(), Pose2D(0.5, 0.0, 0.0), noise, 20000);
  const Spread backwards = sample(Pose2D(), Pose2D(-0.5, 0.0, 0.0), noise, 20000);
  EXPECT_NEAR(backwards.sd_theta / forwards.sd_theta, 1.0, 0.1);
  EXPECT_NEAR(backwards.sd_along / forwards.sd_along, 1.0, 0.1);
}

// The draws centre on the odometry, from any start pose.
TEST(MotionModel, TheSampledMeanFollowsTheOdometry) {
  const MotionNoise noise;
  const Pose2D delta(0.5, 0.1, 0.2);
  const Spread s = sample(Pose2D(3.0, 1.0, -2.0), delta, noise, 40000);
  // Heading noise bends the mean a little short (E[cos] < 1): millimetres here.
  EXPECT_NEAR(s.mean_x, delta.x, 0.01);
  EXPECT_NEAR(s.mean_y, delta.y, 0.01);
  EXPECT_NEAR(s.mean_theta, delta.theta, 0.01);
}
