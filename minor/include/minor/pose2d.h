// A planar pose (x, y, yaw) and its group operations in SE(2).
#pragma once

#include <cmath>

namespace minor {

constexpr double kPi = 3.14159265358979323846;

/// Wraps an angle to [-pi, pi).
inline double normalizeAngle(double a) {
  if (a >= -kPi && a < kPi)
    return a;  // the common case, without fmod's cost in the matcher's inner loop
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0.0)
    a += 2.0 * kPi;
  return a - kPi;
}

struct Point2D {
  double x = 0.0;
  double y = 0.0;
};

struct Pose2D {
  double x = 0.0;      // m
  double y = 0.0;      // m
  double theta = 0.0;  // rad, counter-clockwise (REP 103)

  Pose2D() = default;
  Pose2D(double x_, double y_, double theta_) : x(x_), y(y_), theta(theta_) {}

  /// Maps a point given in this pose's frame into the parent frame (report eq. 1).
  Point2D transform(const Point2D& p) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {c * p.x - s * p.y + x, s * p.x + c * p.y + y};
  }

  /// this * other: `other` is expressed in this pose's frame.
  Pose2D compose(const Pose2D& o) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {x + c * o.x - s * o.y, y + s * o.x + c * o.y, normalizeAngle(theta + o.theta)};
  }

  Pose2D inverse() const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {-c * x - s * y, s * x - c * y, normalizeAngle(-theta)};
  }

  /// The pose of `to` expressed in this pose's frame: inverse() * to.
  Pose2D between(const Pose2D& to) const { return inverse().compose(to); }
};

}  // namespace minor
