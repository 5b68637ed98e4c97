// The quality figure and the lost detector.
#include <gtest/gtest.h>

#include "localization_world.h"
#include "minor/localization_quality.h"

namespace minor {

TEST(LocalizationQuality, TheRightPoseExplainsTheScanAndAWrongOneDoesNot) {
  const Room room = makeRooms(1);
  const OccupancyGrid map = mapFromTruth(room);
  Rng rng(1);
  const Pose2D truth(-1.0, -1.5, 0.5);
  const ScanPoints pts = scanAt(room.world, truth, &rng);
  const std::array<double, 9> tight = {1e-4, 0, 0, 0, 1e-4, 0, 0, 0, 1e-4};
  const LocalizationQuality good = assessQuality(map, pts.match, truth, tight, QualityOptions());
  EXPECT_GT(good.match, 0.7);
  EXPECT_TRUE(good.good);
  const LocalizationQuality off =
      assessQuality(map, pts.match, Pose2D(1.0, 1.0, 2.0), tight, QualityOptions());
  EXPECT_LT(off.match, 0.3);
  EXPECT_FALSE(off.good);
  // Particles that disagree make a good match not good enough.
  const std::array<double, 9> wide = {0.5, 0, 0, 0, 0.5, 0, 0, 0, 1e-4};
  const LocalizationQuality spread = assessQuality(map, pts.match, truth, wide, QualityOptions());
  EXPECT_FALSE(spread.good);
  EXPECT_LT(spread.score, good.score);
}

TEST(LostDetector, LostOnlyAfterBadForLongEnoughAndUntilReset) {
  QualityOptions o;
  o.lost_after = 1.0;
  o.lost_after_scans = 5;
  LostDetector d(o);
  LocalizationQuality bad, good;
  good.good = true;
  double t = 0.0;
  // Four bad scans, a good one: the streak starts over.
  for (int k = 0; k < 4; ++k)
    EXPECT_FALSE(d.update(bad, t += 0.1));
  EXPECT_FALSE(d.update(good, t += 0.1));
  // Five bad scans within half a second: not yet (too short a while).
  for (int k = 0; k < 5; ++k)
    EXPECT_FALSE(d.update(bad, t += 0.1));
  bool lost = false;
  for (int k = 0; k < 6 && !lost; ++k)
    lost = d.update(bad, t += 0.1);
  EXPECT_TRUE(lost);
  // Lost stays lost through good scans until a verified pose resets it.
  EXPECT_TRUE(d.update(good, t += 0.1));
  d.reset();
  EXPECT_FALSE(d.lost());
  EXPECT_FALSE(d.update(bad, t += 0.1));
}

}  // namespace minor
