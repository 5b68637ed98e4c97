// The sensor model: how well a scan fits a grid at a pose.
#include <gtest/gtest.h>

#include <cmath>

#include "minor/sensor_model.h"
#include "room_map.h"

using namespace minor;

TEST(SensorModel, NoPointIsADistinctResult) {
  OccupancyGrid g(0.05);
  const ScanFit none = scoreScan(g, {}, Pose2D());
  EXPECT_FALSE(none.valid());
  EXPECT_EQ(none.value, ScanFit::kNoFit);
  const ScanFit some = scoreScan(g, {{1.0, 0.0}}, Pose2D());
  EXPECT_TRUE(some.valid());
  EXPECT_EQ(some.value, int64_t{kCellUnknown} * 1024);
}

TEST(SensorModel, LowestAtTheTruePose) {
  const SyntheticWorld w = roomWorld();
  const Pose2D truth(0.3, -0.2, 0.4);
  const OccupancyGrid g = mapFrom(w, {truth, Pose2D(-1.0, 1.0, 0.0), Pose2D(2.0, -1.0, 2.0)});
  const ScanPoints pts = lds01Points(w, truth);
  const ScanFit at_truth = scoreScan(g, pts.match, truth);
  for (double dx : {-0.15, -0.05, 0.0, 0.05, 0.15})
    for (double dy : {-0.15, -0.05, 0.0, 0.05, 0.15})
      for (double dt : {-0.1, 0.0, 0.1}) {
        if (dx == 0.0 && dy == 0.0 && dt == 0.0)
          continue;
        const ScanFit off =
            scoreScan(g, pts.match, Pose2D(truth.x + dx, truth.y + dy, truth.theta + dt));
        EXPECT_LT(at_truth.value, off.value) << dx << " " << dy << " " << dt;
      }
}
