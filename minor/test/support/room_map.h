// A small furnished room, the LDS-01's scans of it, and a TinySLAM grid mapped
// from a few poses in it: what the scan matcher's and sensor model's tests share.
#pragma once

#include <gtest/gtest.h>

#include <vector>

#include "minor/laser_scan.h"
#include "minor/map_update.h"
#include "minor/occupancy_grid.h"
#include "synthetic_world.h"

namespace minor {

inline SyntheticWorld roomWorld() {
  SyntheticWorld w;
  w.addPolygon({{-3.0, -2.0}, {3.5, -2.0}, {3.5, 2.5}, {-3.0, 2.5}});
  w.addBox(1.2, 0.8, 0.3, 0.2);
  w.addBox(-1.5, -1.0, 0.25, 0.4);
  return w;
}

inline ScanPoints lds01Points(const SyntheticWorld& w, const Pose2D& pose) {
  const LaserScan s = w.scan(pose, 360, -kPi, kPi / 180, 0.12, 3.5);
  ScanPoints pts;
  EXPECT_EQ(convertScan(s, LaserMount(), ScanOptions(), &pts), ScanStatus::kOk);
  return pts;
}

inline OccupancyGrid mapFrom(const SyntheticWorld& w, const std::vector<Pose2D>& poses) {
  OccupancyGrid g(0.05);
  for (int rep = 0; rep < 10; ++rep)
    for (const Pose2D& p : poses)
      updateMap(lds01Points(w, p), p, MapUpdateOptions(), &g);
  return g;
}

}  // namespace minor
