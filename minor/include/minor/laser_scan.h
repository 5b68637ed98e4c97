// A laser scan as the core sees it (ROS-free), and its conversion into points
// in the robot's base frame following REP 117's rules for range values.
#pragma once

#include <string>
#include <vector>

#include "minor/pose2d.h"

namespace minor {

/// The fields of sensor_msgs/LaserScan that matter for mapping.
struct LaserScan {
  double angle_min = 0.0;        // rad
  double angle_max = 0.0;        // rad
  double angle_increment = 0.0;  // rad, may be negative (clockwise lasers)
  double range_min = 0.0;        // m
  double range_max = 0.0;        // m
  double time_increment = 0.0;   // s between beams (0: all beams at the stamp)
  std::vector<float> ranges;     // m
};

/// Where the laser sits on the robot: its pose in the base frame, and whether it
/// is mounted upside down (z axis pointing down, which mirrors its beams).
struct LaserMount {
  Pose2D pose;
  bool upside_down = false;
};

/// At most this many beams in a scan: no planar laser has more, and a message
/// claiming millions must not make the filter allocate for them.
constexpr size_t kMaxBeams = 16384;

/// How ranges are interpreted.
struct ScanOptions {
  /// Hits further than this (or than the scan's range_max) are used as free
  /// space only, as no-return beams are. It also bounds how far one scan can
  /// reach, and so how much map a single message can grow.
  double max_range = 100.0;  // m
  /// No-return beams clear free space up to this length (0: they clear nothing).
  double no_return_clear_range = 0.0;  // m
  /// Hits closer than this to the previous kept match point are left out of scan
  /// matching (not of the map update); 0 keeps every hit.
  double match_point_spacing = 0.0;  // m
};

enum class ScanStatus {
  kOk,
  kEmpty,         // no beams at all
  kTooManyBeams,  // more than kMaxBeams
  kBadGeometry,   // non-finite or inconsistent angle/range fields
  kSizeMismatch,  // angle_min/max/increment disagree with ranges.size()
  kNoValidBeam,   // every beam was NaN, -inf, short or otherwise invalid
};

const char* toString(ScanStatus status);

/// A scan converted to the base frame of the robot.
struct ScanPoints {
  Point2D origin;                   // the laser's position in the base frame
  std::vector<Point2D> hits;        // valid returns
  std::vector<Point2D> clear_ends;  // ends of the free-space rays of no-return beams
  std::vector<Point2D> match;       // the subset of hits used for scan matching
  int invalid_beams = 0;            // NaN, -inf, below range_min, ...
};

/// Whether convertScan would accept the scan, without converting it: its fields
/// agree with each other and at least one beam says something (kOk).
ScanStatus validateScan(const LaserScan& scan, const ScanOptions& options);

/// Validates and converts a scan. On failure, `out` is left empty.
/// `sweep_motion` is how the base moved from the first beam to the last one,
/// expressed in the base frame at the first beam (the scan's stamp); each beam is
/// placed from the base pose at its own time, so a scan taken while turning is not
/// skewed. The identity leaves beams where a static laser would see them.
ScanStatus convertScan(const LaserScan& scan, const LaserMount& mount, const ScanOptions& options,
                       ScanPoints* out, const Pose2D& sweep_motion = Pose2D());

/// The angle of beam k in the laser frame: angle_min + k * angle_increment.
inline double beamAngle(const LaserScan& scan, size_t k) {
  return scan.angle_min + static_cast<double>(k) * scan.angle_increment;
}

}  // namespace minor
