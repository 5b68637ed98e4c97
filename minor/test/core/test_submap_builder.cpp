// Submaps: a likelihood field of their hits and the reach of their rays, in the
// frame of their first scan.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "minor/submap_builder.h"

using namespace minor;

namespace {

std::shared_ptr<const CompactScan> oneHit(float x, float y) {
  auto s = std::make_shared<CompactScan>();
  s->hits = {x, y};
  return s;
}

uint16_t fieldAt(const Submap& s, double x, double y) {
  return s.field.value(s.field.cellIndex(x), s.field.cellIndex(y));
}

}  // namespace

TEST(SubmapBuilder, ScanPointsWithinKeepsNearPointsSpacedApart) {
  CompactScan s;
  s.origin_x = 0.1f;
  s.hits = {1.0f, 0.0f, 1.02f, 0.0f, 1.2f, 0.0f, 30.0f, 0.0f, 2.0f, 0.0f};
  const auto all = scanPointsWithin(s, 25.0, 0.0);
  ASSERT_EQ(all.size(), 4u);  // the hit 29.9 m from the laser is left out
  EXPECT_FLOAT_EQ(static_cast<float>(all[3].x), 2.0f);
  const auto spaced = scanPointsWithin(s, 25.0, 0.1);
  ASSERT_EQ(spaced.size(), 3u);  // 1.02 is within 0.1 m of 1.0
  EXPECT_FLOAT_EQ(static_cast<float>(spaced[1].x), 1.2f);
  EXPECT_TRUE(scanPointsWithin(s, 0.5, 0.0).empty());
}

TEST(SubmapBuilder, ToScanPointsKeepsOriginHitsAndClears) {
  CompactScan s;
  s.origin_x = 0.2f;
  s.origin_y = -0.1f;
  s.hits = {1.0f, 2.0f, 3.0f, 4.0f};
  s.clears = {5.0f, 6.0f};
  const ScanPoints p = toScanPoints(s);
  EXPECT_FLOAT_EQ(static_cast<float>(p.origin.x), 0.2f);
  EXPECT_FLOAT_EQ(static_cast<float>(p.origin.y), -0.1f);
  ASSERT_EQ(p.hits.size(), 2u);
  EXPECT_DOUBLE_EQ(p.hits[1].x, 3.0);
  EXPECT_DOUBLE_EQ(p.hits[1].y, 4.0);
  ASSERT_EQ(p.clear_ends.size(), 1u);
  EXPECT_DOUBLE_EQ(p.clear_ends[0].y, 6.0);
}

// Each scan's hits land in the first scan's frame where its pose puts them; the
// field is 0 on a hit, rises away from it and is unknown beyond three of its
// standard deviations; the rays' reach counts the cells they crossed.
TEST(SubmapBuilder, HitsLandInTheFirstScansFrame) {
  const Pose2D anchor(5.0, 5.0, kPi / 2);
  std::vector<PosedScan> scans = {{anchor, oneHit(1.0f, 0.0f)},
                                  {anchor.compose(Pose2D(0.0, 1.0, 0.0)), oneHit(1.0f, 0.0f)},
                                  {anchor.compose(Pose2D(0.0, 2.0, 0.0)), nullptr}};
  const Submap s = buildSubmap(scans, 25.0, 0.05);
  EXPECT_EQ(fieldAt(s, 1.01, 0.01), 0);
  EXPECT_EQ(fieldAt(s, 1.01, 1.01), 0);
  const uint16_t near = fieldAt(s, 1.06, 0.01), farther = fieldAt(s, 1.11, 0.01);
  EXPECT_GT(near, 0);
  EXPECT_GT(farther, near);
  EXPECT_LT(farther, kCellUnknown);
  EXPECT_EQ(fieldAt(s, 1.51, 0.01), kCellUnknown);
  EXPECT_EQ(fieldAt(s, 2.0, -2.0), kCellUnknown);
  // The ray from the first scan's laser crossed (0.5, 0), ended at (1, 0).
  EXPECT_GT(s.reach.visits(s.field.cellIndex(0.51), s.field.cellIndex(0.01)), 0);
  EXPECT_GT(s.reach.hits(s.field.cellIndex(1.01), s.field.cellIndex(0.01)), 0);
  EXPECT_EQ(s.reach.visits(s.field.cellIndex(-0.5), s.field.cellIndex(0.01)), 0);
}

// Hits beyond max_range are left out of the submap, rays and field alike.
TEST(SubmapBuilder, FarHitsAreLeftOut) {
  const Submap s = buildSubmap({{Pose2D(), oneHit(10.0f, 0.0f)}}, 5.0, 0.05);
  EXPECT_EQ(fieldAt(s, 10.01, 0.01), kCellUnknown);
  EXPECT_EQ(s.reach.visits(s.field.cellIndex(5.01), s.field.cellIndex(0.01)), 0);
  const Submap none = buildSubmap({}, 5.0, 0.05);
  EXPECT_EQ(fieldAt(none, 0.0, 0.0), kCellUnknown);
}
