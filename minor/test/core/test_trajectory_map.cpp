#include <gtest/gtest.h>

#include <cmath>

#include "minor/laser_scan.h"
#include "minor/trajectory_map.h"
#include "synthetic_world.h"

using namespace minor;

namespace {

// A 4 m x 3 m box room seen from a few poses with noisy ranges.
std::vector<PosedScan> roomScans(double sigma) {
  SyntheticWorld w;
  w.addPolygon({{-2.0, -1.5}, {2.0, -1.5}, {2.0, 1.5}, {-2.0, 1.5}});
  Rng rng(3);
  std::vector<PosedScan> scans;
  for (int i = 0; i < 40; ++i) {
    const Pose2D pose(-1.0 + 0.05 * i, 0.3 * std::sin(0.2 * i), 0.05 * i);
    ScanPoints pts;
    ScanOptions opt;
    opt.no_return_clear_range = 1.0;
    EXPECT_EQ(convertScan(w.scan(pose, 360, -kPi, kPi / 180, 0.12, 3.5, sigma, &rng), LaserMount(),
                          opt, &pts),
              ScanStatus::kOk);
    scans.push_back({pose, std::make_shared<const CompactScan>(compactScan(pts))});
  }
  return scans;
}

int8_t at(const DenseMap& m, double x, double y) {
  const int cx = static_cast<int>(std::floor((x - m.origin_x) / m.resolution));
  const int cy = static_cast<int>(std::floor((y - m.origin_y) / m.resolution));
  if (cx < 0 || cy < 0 || cx >= m.width || cy >= m.height)
    return -2;
  return m.occupancy[static_cast<size_t>(cy) * m.width + cx];
}

}  // namespace

TEST(TrajectoryMap, WallsOccupiedInsideFreeOutsideUnknown) {
  const DenseMap m = renderMap(roomScans(0.0), 0.05);
  EXPECT_EQ(at(m, 0.0, 0.0), 0);
  EXPECT_EQ(at(m, 1.0, -1.0), 0);
  // Walls at x = +-2 and y = +-1.5 (a hit lands in the cell on either side of a
  // boundary, so look at both).
  for (double y = -1.2; y <= 1.2; y += 0.3) {
    EXPECT_TRUE(at(m, 2.01, y) == 100 || at(m, 1.99, y) == 100) << y;
    EXPECT_TRUE(at(m, -2.01, y) == 100 || at(m, -1.99, y) == 100) << y;
  }
  // Nothing beyond the walls is known, and the middle of the room has no obstacle.
  EXPECT_LT(at(m, 2.2, 0.0), 0);
  for (double x = -1.7; x <= 1.7; x += 0.1)
    EXPECT_NE(at(m, x, 0.0), 100) << x;
}

TEST(TrajectoryMap, NoisyWallsStayThin) {
  const DenseMap m = renderMap(roomScans(0.03), 0.05);
  // Count occupied cells on a line across the right wall: the core stays within
  // two or three cells although hits spread over about +-2 sigma = 6 cm.
  for (double y = -1.0; y <= 1.0; y += 0.5) {
    int occupied = 0;
    for (double x = 1.6; x <= 2.4; x += 0.05)
      occupied += at(m, x + 0.025, y) == 100;
    EXPECT_GE(occupied, 1) << y;
    EXPECT_LE(occupied, 3) << y;
  }
  RenderOptions no_peak;
  no_peak.peak_fraction = 0.0;
  const DenseMap thick = renderMap(roomScans(0.03), 0.05, no_peak);
  int a = 0, b = 0;
  for (size_t i = 0; i < m.occupancy.size(); ++i)
    a += m.occupancy[i] == 100;
  for (size_t i = 0; i < thick.occupancy.size(); ++i)
    b += thick.occupancy[i] == 100;
  EXPECT_LT(a, b);
}

TEST(TrajectoryMap, EmptyInputGivesAnUnknownCell) {
  const DenseMap m = renderMap({}, 0.05);
  EXPECT_EQ(m.width, 1);
  EXPECT_EQ(m.occupancy[0], -1);
}
