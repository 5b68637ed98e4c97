// A pose at every scan stamp, from the filter's poses at the scans it processed
// and odometry at all of them (the offline runner's trajectory output).
#pragma once

#include <optional>
#include <vector>

#include "minor/particle_filter.h"
#include "minor/pose2d.h"

namespace minor {

struct ScanStamp {
  double stamp;                // s
  std::optional<Pose2D> odom;  // odometry pose of the base at the stamp, if known
  bool updated = false;        // the filter processed this scan
};

/// A scan between updates placed by a match (ParticleFilter::track): its pose
/// relative to the best particle's pose at the last update.
struct TrackedMotion {
  double stamp;  // s
  Pose2D motion;
};

/// Splices tracked matches into the odometry of `scans` (time order): a tracked
/// scan's odometry becomes that
/// of the last update composed with its match's motion, and every later
/// increment stays odometry's, so denseTrajectory follows the matches.
void spliceTracked(const std::vector<TrackedMotion>& tracked, std::vector<ScanStamp>* scans);

/// `scans` and `history` (the best particle's poses at the scans it processed)
/// in time order. At a processed scan the pose is the filter's; in between, the
/// odometry path from the last processed scan, bent so that it meets the next
/// one: the correction the filter made there, spread along the path by distance
/// travelled (by heading for a turn on the spot). After the last processed scan
/// odometry is carried forward; scans before the first one get no pose.
std::vector<StampedPose> denseTrajectory(const std::vector<ScanStamp>& scans,
                                         const std::vector<StampedPose>& history);

}  // namespace minor
