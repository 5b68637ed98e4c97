// A polygon world that ray-casts laser scans: ground truth for the core's tests
// and benchmarks, no simulator or ROS needed.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "minor/laser_scan.h"
#include "minor/pose2d.h"
#include "minor/rng.h"

namespace minor {

class SyntheticWorld {
 public:
  struct Segment {
    Point2D a, b;
  };

  void addSegment(Point2D a, Point2D b) { segments_.push_back({a, b}); }

  /// A closed polygon through the given corners.
  void addPolygon(const std::vector<Point2D>& corners) {
    for (size_t i = 0; i < corners.size(); ++i)
      addSegment(corners[i], corners[(i + 1) % corners.size()]);
  }

  void addBox(double cx, double cy, double half_w, double half_h) {
    addPolygon({{cx - half_w, cy - half_h},
                {cx + half_w, cy - half_h},
                {cx + half_w, cy + half_h},
                {cx - half_w, cy + half_h}});
  }

  const std::vector<Segment>& segments() const { return segments_; }

  /// Distance along a ray to the nearest segment, +inf if none.
  double castRay(const Point2D& o, double angle) const {
    const double dx = std::cos(angle), dy = std::sin(angle);
    double best = std::numeric_limits<double>::infinity();
    for (const Segment& s : segments_) {
      const double ex = s.b.x - s.a.x, ey = s.b.y - s.a.y;
      const double den = dx * ey - dy * ex;
      if (std::abs(den) < 1e-12)
        continue;
      const double wx = s.a.x - o.x, wy = s.a.y - o.y;
      const double t = (wx * ey - wy * ex) / den;
      const double u = (wx * dy - wy * dx) / den;
      if (t > 1e-9 && u >= 0.0 && u <= 1.0 && t < best)
        best = t;
    }
    return best;
  }

  /// A scan from a laser at `laser` (world frame) with the given geometry; beams
  /// with nothing in range read +inf. Gaussian range noise of `sigma` metres.
  LaserScan scan(const Pose2D& laser, int beams, double angle_min, double increment,
                 double range_min, double range_max, double sigma = 0.0, Rng* rng = nullptr) const {
    LaserScan s;
    s.angle_min = angle_min;
    s.angle_increment = increment;
    s.angle_max = angle_min + (beams - 1) * increment;
    s.range_min = range_min;
    s.range_max = range_max;
    s.ranges.resize(static_cast<size_t>(beams));
    for (int k = 0; k < beams; ++k) {
      double r = castRay({laser.x, laser.y}, laser.theta + angle_min + k * increment);
      if (std::isfinite(r) && sigma > 0.0 && rng)
        r += rng->normal(sigma);
      s.ranges[static_cast<size_t>(k)] =
          r > range_max ? std::numeric_limits<float>::infinity() : static_cast<float>(r);
    }
    return s;
  }

 private:
  std::vector<Segment> segments_;
};

}  // namespace minor
