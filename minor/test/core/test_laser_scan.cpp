#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "minor/laser_scan.h"
#include "minor/pose2d.h"
#include "minor/rng.h"

using minor::convertScan;
using minor::kPi;
using minor::LaserMount;
using minor::LaserScan;
using minor::Point2D;
using minor::Pose2D;
using minor::ScanOptions;
using minor::ScanPoints;
using minor::ScanStatus;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

LaserScan makeScan(int beams, double angle_min, double increment, float range) {
  LaserScan s;
  s.angle_min = angle_min;
  s.angle_increment = increment;
  s.angle_max = angle_min + (beams - 1) * increment;
  s.range_min = 0.12;
  s.range_max = 3.5;
  s.ranges.assign(static_cast<size_t>(beams), range);
  return s;
}

}  // namespace

// Every supported geometry puts each beam's end point where its angle says.
TEST(ConvertScan, GeometrySweep) {
  struct Case {
    int beams;
    double angle_min, increment;
  };
  const Case cases[] = {
      {360, -kPi, kPi / 180},          // the report's LDS-01
      {360, 0.0, 2 * kPi / 360},       // the TurtleBot3 driver's 0..2pi
      {180, -kPi / 2, kPi / 180},      // Radish logs
      {682, -2.0944, 4.1888 / 681},    // Hokuyo URG-04LX
      {1081, -2.3562, 4.7124 / 1080},  // UTM-30LX
      {360, kPi, -kPi / 180},          // clockwise laser
  };
  for (const Case& c : cases) {
    for (bool upside_down : {false, true}) {
      LaserScan s = makeScan(c.beams, c.angle_min, c.increment, 2.0f);
      LaserMount mount{Pose2D(0.1, -0.05, 0.3), upside_down};
      ScanPoints pts;
      ASSERT_EQ(convertScan(s, mount, ScanOptions(), &pts), ScanStatus::kOk);
      ASSERT_EQ(pts.hits.size(), static_cast<size_t>(c.beams));
      EXPECT_NEAR(pts.origin.x, 0.1, 1e-12);
      for (int k = 0; k < c.beams; k += 17) {
        const double a = (upside_down ? -1 : 1) * (c.angle_min + k * c.increment);
        const Point2D expect = mount.pose.transform({2.0 * std::cos(a), 2.0 * std::sin(a)});
        EXPECT_NEAR(pts.hits[k].x, expect.x, 1e-6) << c.beams << " beam " << k;
        EXPECT_NEAR(pts.hits[k].y, expect.y, 1e-6) << c.beams << " beam " << k;
      }
    }
  }
}

TEST(ConvertScan, UpsideDownMirrorsLeftAndRight) {
  LaserScan s = makeScan(3, -kPi / 2, kPi / 2, 1.0f);  // right, ahead, left
  ScanPoints pts;
  ASSERT_EQ(convertScan(s, LaserMount{Pose2D(), true}, ScanOptions(), &pts), ScanStatus::kOk);
  EXPECT_NEAR(pts.hits[0].y, 1.0, 1e-9);  // first beam now points left
  EXPECT_NEAR(pts.hits[2].y, -1.0, 1e-9);
}

TEST(ConvertScan, Rep117RangeRules) {
  LaserScan s = makeScan(8, 0.0, 0.1, 1.0f);
  s.ranges = {1.0f, kInf, kNaN, -kInf, 0.0f, 0.05f, 3.5f, 9.0f};
  ScanOptions opt;
  opt.no_return_clear_range = 2.0;
  ScanPoints pts;
  ASSERT_EQ(convertScan(s, LaserMount(), opt, &pts), ScanStatus::kOk);
  EXPECT_EQ(pts.hits.size(), 2u);        // 1.0 and 3.5 (range_max is inclusive)
  EXPECT_EQ(pts.clear_ends.size(), 2u);  // +inf and the driver's 9.0 > range_max
  EXPECT_EQ(pts.invalid_beams, 4);       // NaN, -inf, 0.0, below range_min
  for (const Point2D& e : pts.clear_ends)
    EXPECT_NEAR(std::hypot(e.x, e.y), 2.0, 1e-9);

  opt.no_return_clear_range = 0.0;  // no-return beams then clear nothing
  ASSERT_EQ(convertScan(s, LaserMount(), opt, &pts), ScanStatus::kOk);
  EXPECT_TRUE(pts.clear_ends.empty());
}

TEST(ConvertScan, MaxRangeTurnsFarHitsIntoClearing) {
  LaserScan s = makeScan(2, 0.0, 0.1, 3.0f);
  s.ranges = {1.0f, 3.0f};
  ScanOptions opt;
  opt.max_range = 2.0;
  opt.no_return_clear_range = 2.5;
  ScanPoints pts;
  ASSERT_EQ(convertScan(s, LaserMount(), opt, &pts), ScanStatus::kOk);
  EXPECT_EQ(pts.hits.size(), 1u);
  ASSERT_EQ(pts.clear_ends.size(), 1u);
  EXPECT_NEAR(std::hypot(pts.clear_ends[0].x, pts.clear_ends[0].y), 2.5, 1e-6);
}

TEST(ConvertScan, MatchPointSpacingThinsOnlyTheMatchSet) {
  LaserScan s = makeScan(360, -kPi, kPi / 180, 0.5f);  // beams 8.7 mm apart
  ScanOptions opt;
  opt.match_point_spacing = 0.05;
  ScanPoints pts;
  ASSERT_EQ(convertScan(s, LaserMount(), opt, &pts), ScanStatus::kOk);
  EXPECT_EQ(pts.hits.size(), 360u);
  EXPECT_LT(pts.match.size(), 80u);
  EXPECT_GT(pts.match.size(), 50u);
  for (size_t i = 1; i < pts.match.size(); ++i)
    EXPECT_GE(std::hypot(pts.match[i].x - pts.match[i - 1].x, pts.match[i].y - pts.match[i - 1].y),
              0.05 - 1e-9);
}

TEST(ConvertScan, BadInputIsRejectedWithAStatus) {
  ScanPoints pts;
  LaserScan empty = makeScan(0, 0.0, 0.1, 1.0f);
  EXPECT_EQ(convertScan(empty, LaserMount(), ScanOptions(), &pts), ScanStatus::kEmpty);

  LaserScan nan_angle = makeScan(10, 0.0, 0.1, 1.0f);
  nan_angle.angle_increment = std::nan("");
  EXPECT_EQ(convertScan(nan_angle, LaserMount(), ScanOptions(), &pts), ScanStatus::kBadGeometry);

  LaserScan bad_range = makeScan(10, 0.0, 0.1, 1.0f);
  bad_range.range_max = 0.0;
  EXPECT_EQ(convertScan(bad_range, LaserMount(), ScanOptions(), &pts), ScanStatus::kBadGeometry);

  LaserScan zero_inc = makeScan(10, 0.0, 0.1, 1.0f);
  zero_inc.angle_increment = 0.0;
  EXPECT_EQ(convertScan(zero_inc, LaserMount(), ScanOptions(), &pts), ScanStatus::kBadGeometry);

  LaserScan mismatch = makeScan(10, 0.0, 0.1, 1.0f);
  mismatch.ranges.resize(20);  // angle_max says 10 beams
  EXPECT_EQ(convertScan(mismatch, LaserMount(), ScanOptions(), &pts), ScanStatus::kSizeMismatch);

  LaserScan off_by_one = makeScan(10, 0.0, 0.1, 1.0f);
  off_by_one.angle_max += 0.1;  // angle_max one past the last beam: common, accepted
  EXPECT_EQ(convertScan(off_by_one, LaserMount(), ScanOptions(), &pts), ScanStatus::kOk);

  LaserScan all_bad = makeScan(10, 0.0, 0.1, kNaN);
  EXPECT_EQ(convertScan(all_bad, LaserMount(), ScanOptions(), &pts), ScanStatus::kNoValidBeam);
  EXPECT_TRUE(pts.hits.empty());
}

// The shell validates a scan before its stamp and the travel gate are looked at;
// the verdict must be the one the conversion would give, for any scan.
TEST(LaserScan, ValidationAgreesWithConversion) {
  minor::Rng rng(42);
  const float specials[] = {0.0f, kNaN, kInf, -kInf, 0.05f, 3.6f, 150.0f};
  for (int trial = 0; trial < 3000; ++trial) {
    LaserScan s = makeScan(1 + static_cast<int>(rng.uniform() * 8), -1.0, 0.1, 1.0f);
    for (float& r : s.ranges)
      r = rng.uniform() < 0.5 ? specials[static_cast<int>(rng.uniform() * 7) % 7]
                              : static_cast<float>(rng.uniform() * 4.0);
    if (rng.uniform() < 0.1)
      s.angle_increment = kNaN;
    if (rng.uniform() < 0.1)
      s.range_min = 5.0;
    ScanOptions o;
    o.no_return_clear_range = rng.uniform() < 0.5 ? 0.0 : 2.0;
    o.max_range = rng.uniform() < 0.5 ? 100.0 : 2.0;
    ScanPoints pts;
    EXPECT_EQ(minor::validateScan(s, o), convertScan(s, LaserMount(), o, &pts))
        << "trial " << trial;
  }
}
