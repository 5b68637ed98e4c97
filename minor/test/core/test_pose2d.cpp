// Poses and points in the plane: composition, inversion, angles.
#include <gtest/gtest.h>

#include <cmath>

#include "minor/pose2d.h"

using minor::kPi;
using minor::Point2D;
using minor::Pose2D;

TEST(Pose2D, TransformRoundTrips) {
  const Pose2D a(1.5, -0.7, 2.9), b(-0.3, 2.2, -1.2);
  const Pose2D ab = a.compose(b);
  const Pose2D back = a.between(ab);
  EXPECT_NEAR(back.x, b.x, 1e-12);
  EXPECT_NEAR(back.y, b.y, 1e-12);
  EXPECT_NEAR(back.theta, b.theta, 1e-12);
  const Pose2D id = a.compose(a.inverse());
  EXPECT_NEAR(id.x, 0.0, 1e-12);
  EXPECT_NEAR(id.y, 0.0, 1e-12);
  EXPECT_NEAR(id.theta, 0.0, 1e-12);
  // Report eq. 1 for a point.
  const Point2D p = a.transform({2.0, 1.0});
  EXPECT_NEAR(p.x, 2.0 * std::cos(2.9) - 1.0 * std::sin(2.9) + 1.5, 1e-12);
  EXPECT_NEAR(p.y, 2.0 * std::sin(2.9) + 1.0 * std::cos(2.9) - 0.7, 1e-12);
  const Point2D q = a.inverse().transform(p);
  EXPECT_NEAR(q.x, 2.0, 1e-12);
  EXPECT_NEAR(q.y, 1.0, 1e-12);
}

TEST(Pose2D, NormalizeAngle) {
  EXPECT_NEAR(minor::normalizeAngle(3 * kPi), -kPi, 1e-12);
  EXPECT_NEAR(minor::normalizeAngle(-2.5 * kPi), -0.5 * kPi, 1e-12);
  EXPECT_NEAR(minor::normalizeAngle(0.3), 0.3, 1e-15);
}
