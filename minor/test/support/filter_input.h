// Feeds a synthetic LaserScan to the filter the way the node does: converted to
// points once, then handed over (tests and benchmarks only).
#pragma once

#include <optional>
#include <stdexcept>

#include "minor/laser_scan.h"
#include "minor/particle_filter.h"

namespace minor {

inline UpdateResult addScan(ParticleFilter* pf, const LaserScan& scan, double stamp,
                            const std::optional<Pose2D>& odom) {
  ScanPoints points;
  const ScanStatus status = convertScan(scan, LaserMount(), pf->options().scan, &points);
  if (status != ScanStatus::kOk)
    throw std::runtime_error(std::string("synthetic scan not convertible: ") + toString(status));
  return pf->addPoints(points, stamp, odom);
}

}  // namespace minor
