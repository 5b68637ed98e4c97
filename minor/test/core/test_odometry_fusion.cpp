#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "filter_input.h"
#include "minor/map_update.h"
#include "minor/odometry_fusion.h"
#include "minor/particle_filter.h"
#include "minor/scan_matcher.h"
#include "synthetic_world.h"

using namespace minor;

namespace {

ScanOptions corridorScanOptions() {
  ScanOptions o;
  o.match_point_spacing = 0.05;
  o.no_return_clear_range = 2.0;
  return o;
}

// Two straight walls 1.5 m apart, longer than the laser's 3.5 m range, turned
// by `heading` (so that the grid's axes are not the corridor's).
SyntheticWorld corridor(double heading) {
  const Pose2D frame(0.0, 0.0, heading);
  auto at = [&](double x, double y) { return frame.transform(Point2D{x, y}); };
  SyntheticWorld w;
  w.addSegment(at(-5.0, -0.75), at(45.0, -0.75));
  w.addSegment(at(-5.0, 0.75), at(45.0, 0.75));
  w.addSegment(at(-5.0, -0.75), at(-5.0, 0.75));
  return w;
}

// The scan of the 31st pose and the map written from the 30 true poses before
// it (every 0.24 m along the corridor).
struct CorridorScene {
  OccupancyGrid map{0.05};
  std::vector<Point2D> points;
  Pose2D truth;
  double fit_weight = 0.0;
};

CorridorScene corridorScene(double heading) {
  const double step = 0.24;
  const int k = 30;
  const SyntheticWorld w = corridor(heading);
  const ScanOptions so = corridorScanOptions();
  CorridorScene c;
  Rng rng(7);
  const Pose2D frame(0.0, 0.0, heading);
  for (int i = 0; i <= k; ++i) {
    const Pose2D truth = frame.compose(Pose2D(i * step, 0.0, 0.0));
    ScanPoints pts;
    convertScan(w.scan(truth, 360, -kPi, kPi / 180, 0.12, 3.5, 0.01, &rng), LaserMount(), so, &pts);
    if (i < k) {
      updateMap(pts, truth, MapUpdateOptions(), &c.map);
    } else {
      c.points = pts.match;
      c.truth = truth;
    }
  }
  c.fit_weight = static_cast<double>(c.points.size()) / 7.0;
  return c;
}

double alongShare(const FreeDirection& f, double heading) {
  return std::abs(f.dx * std::cos(heading) + f.dy * std::sin(heading));
}

}  // namespace

// The matcher's information in a featureless corridor, whichever way it runs
// across the grid: its weakest direction is the corridor's, and weak enough to
// count as free. The Hessian of the cost (by differences of four cells) gets
// this right only when the corridor runs along a grid axis.
TEST(OdometryFusion, TheInformationInACorridorIsWeakestAlongIt) {
  const OdometryFusionOptions o;
  for (double heading : {0.0, 0.5, 2.0}) {
    const CorridorScene c = corridorScene(heading);
    const FreeDirection f =
        weakestDirection(matchSecantInformation(c.map, c.points, c.truth, c.fit_weight, o.step));
    const FreeDirection hessian =
        weakestDirection(matchHessian(c.map, c.points, c.truth, c.fit_weight, nullptr, 0.02, 0.2));
    std::printf(
        "corridor at %.1f rad: along %.1f, across %.1f, direction (%.3f, %.3f); the "
        "Hessian's: %.1f, %.1f, (%.3f, %.3f)\n",
        heading, f.weakest, f.strongest, f.dx, f.dy, hessian.weakest, hessian.strongest, hessian.dx,
        hessian.dy);
    EXPECT_GT(alongShare(f, heading), 0.99) << "heading " << heading;
    EXPECT_GT(f.strongest, 100.0);
    EXPECT_LT(f.weakest, o.free_ratio * f.strongest) << "heading " << heading;
  }
  // A square room pins both directions.
  SyntheticWorld room;
  room.addBox(0.0, 0.0, 2.0, 1.5);
  OccupancyGrid g(0.05);
  Rng rng(3);
  ScanPoints pts;
  for (int i = 0; i < 5; ++i) {
    pts = ScanPoints();
    convertScan(room.scan(Pose2D(0.1 * i, 0.0, 0.0), 360, -kPi, kPi / 180, 0.12, 3.5, 0.01, &rng),
                LaserMount(), corridorScanOptions(), &pts);
    if (i < 4)
      updateMap(pts, Pose2D(0.1 * i, 0.0, 0.0), MapUpdateOptions(), &g);
  }
  const FreeDirection r =
      weakestDirection(matchSecantInformation(g, pts.match, Pose2D(0.4, 0.0, 0.0), 20.0, o.step));
  std::printf("room: weakest %.1f, strongest %.1f\n", r.weakest, r.strongest);
  EXPECT_GT(r.weakest, o.free_ratio * r.strongest);
}

TEST(OdometryFusion, OnlyTheFreeDirectionFollowsTheOdometry) {
  // Free along x (no curvature), pinned across; the prediction is 0.1 m ahead
  // and 0.05 m aside: the fused pose takes the prediction's x and keeps the
  // match's y and heading.
  const std::array<double, 9> info = {0.0, 0.0, 0.0, 0.0, 2000.0, 0.0, 0.0, 0.0, 3000.0};
  const Pose2D matched(1.0, 2.0, 0.3), predicted(1.1, 2.05, 0.35);
  const Pose2D f = fuseFreeDirection(matched, info, predicted);
  EXPECT_NEAR(f.x, 1.1, 1e-9);
  EXPECT_NEAR(f.y, 2.0, 1e-9);
  EXPECT_DOUBLE_EQ(f.theta, 0.3);
  // Some information along it, or a negative curvature (a flat, noisy cost),
  // below a tenth of the across-track one: still free.
  std::array<double, 9> weak = info;
  weak[0] = 150.0;
  EXPECT_NEAR(fuseFreeDirection(matched, weak, predicted).x, 1.1, 1e-9);
  weak[0] = -50.0;
  EXPECT_NEAR(fuseFreeDirection(matched, weak, predicted).x, 1.1, 1e-9);
  // A scan that pins both directions keeps its match.
  std::array<double, 9> both = info;
  both[0] = 500.0;
  const Pose2D kept = fuseFreeDirection(matched, both, predicted);
  EXPECT_EQ(kept.x, matched.x);
  EXPECT_EQ(kept.y, matched.y);
  // Nothing pins anything (no information at all): no direction is told from another.
  const std::array<double, 9> none{};
  EXPECT_EQ(fuseFreeDirection(matched, none, predicted).x, matched.x);
  // A corridor along the diagonal: the shift is along the diagonal only.
  const std::array<double, 9> diag = {1000.0, -1000.0, 0.0, -1000.0, 1000.0, 0.0, 0.0, 0.0, 1.0};
  const Pose2D d = fuseFreeDirection(Pose2D(), diag, Pose2D(0.2, 0.0, 0.0));
  EXPECT_NEAR(d.x, 0.1, 1e-9);
  EXPECT_NEAR(d.y, 0.1, 1e-9);
}

namespace {

// The filter down a featureless corridor with perfect odometry: how long the
// estimated path is against the driven one.
double corridorPathRatio(bool odom_fusion, uint64_t seed) {
  const SyntheticWorld w = corridor(0.0);
  SlamOptions o;
  o.particles = 4;
  o.threads = 2;
  o.seed = seed;
  o.odom_fusion = odom_fusion;
  o.scan = corridorScanOptions();
  ParticleFilter pf(o);
  Rng rng(seed + 1);
  const double step = 0.24;
  const int steps = 125;  // 30 m
  Pose2D truth;
  for (int i = 0; i <= steps; ++i) {
    addScan(&pf, w.scan(truth, 360, -kPi, kPi / 180, 0.12, 3.5, 0.01, &rng), 0.2 * i, truth);
    truth = truth.compose(Pose2D(step, 0.0, 0.0));
  }
  const std::vector<StampedPose> path = pf.bestTrajectory();
  double length = 0.0;
  for (size_t i = 1; i < path.size(); ++i)
    length += std::hypot(path[i].pose.x - path[i - 1].pose.x, path[i].pose.y - path[i - 1].pose.y);
  return length / (step * steps);
}

}  // namespace

// Without fusion the climb comes out short here (the grid's walls are darker
// where the robot has been, so each scan fits a little better pulled back).
TEST(OdometryFusion, AFeaturelessCorridorWithPerfectOdometryKeepsItsLength) {
  for (uint64_t seed : {1, 2, 3}) {
    const double fused = corridorPathRatio(true, seed);
    const double climb = corridorPathRatio(false, seed);
    std::printf(
        "featureless corridor, seed %d: path %.4f of the true length (%.4f without "
        "fusion)\n",
        static_cast<int>(seed), fused, climb);
    EXPECT_NEAR(fused, 1.0, 0.005) << "seed " << seed;
  }
}
