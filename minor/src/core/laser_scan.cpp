#include "minor/laser_scan.h"

#include <algorithm>
#include <cmath>

namespace minor {

const char* toString(ScanStatus status) {
  switch (status) {
    case ScanStatus::kOk:
      return "ok";
    case ScanStatus::kEmpty:
      return "scan has no beams";
    case ScanStatus::kTooManyBeams:
      return "scan has more beams than any planar laser (16384)";
    case ScanStatus::kBadGeometry:
      return "scan has non-finite or inconsistent angle/range fields";
    case ScanStatus::kSizeMismatch:
      return "angle_min/angle_max/angle_increment disagree with the number of ranges";
    case ScanStatus::kNoValidBeam:
      return "scan has no valid beam";
  }
  return "unknown status";
}

namespace {

bool geometryIsSane(const LaserScan& s) {
  if (!std::isfinite(s.angle_min) || !std::isfinite(s.angle_max) ||
      !std::isfinite(s.angle_increment) || !std::isfinite(s.range_min) ||
      !std::isfinite(s.range_max))
    return false;
  if (s.range_min < 0.0 || s.range_max <= s.range_min)
    return false;
  if (s.ranges.size() > 1 && s.angle_increment == 0.0)
    return false;
  // More than a full turn and a bit is not a planar laser.
  if (std::abs(s.angle_increment) * static_cast<double>(s.ranges.size()) > 2.0 * kPi + 0.1)
    return false;
  return true;
}

bool sizeAgrees(const LaserScan& s) {
  if (s.ranges.size() < 2)
    return true;
  const double expected =
      s.angle_min + static_cast<double>(s.ranges.size() - 1) * s.angle_increment;
  // Drivers disagree on whether angle_max is the last beam or one past it; accept
  // both, reject anything further off.
  return std::abs(expected - s.angle_max) <= std::abs(s.angle_increment) * 1.01 + 1e-6;
}

ScanStatus checkFields(const LaserScan& scan) {
  if (scan.ranges.empty())
    return ScanStatus::kEmpty;
  if (scan.ranges.size() > kMaxBeams)
    return ScanStatus::kTooManyBeams;
  if (!geometryIsSane(scan))
    return ScanStatus::kBadGeometry;
  if (!sizeAgrees(scan))
    return ScanStatus::kSizeMismatch;
  return ScanStatus::kOk;
}

}  // namespace

ScanStatus validateScan(const LaserScan& scan, const ScanOptions& options) {
  const ScanStatus fields = checkFields(scan);
  if (fields != ScanStatus::kOk)
    return fields;
  const double max_hit = std::min(options.max_range, scan.range_max);
  const bool clears = options.no_return_clear_range > 0.0;
  for (const float r : scan.ranges) {
    const bool no_return = (std::isinf(r) && r > 0) || (std::isfinite(r) && r > scan.range_max);
    if (no_return) {
      if (clears)
        return ScanStatus::kOk;
    } else if (std::isfinite(r) && r >= scan.range_min && (r <= max_hit || clears)) {
      return ScanStatus::kOk;
    }
  }
  return ScanStatus::kNoValidBeam;
}

ScanStatus convertScan(const LaserScan& scan, const LaserMount& mount, const ScanOptions& options,
                       ScanPoints* out, const Pose2D& sweep_motion) {
  *out = ScanPoints();
  const ScanStatus fields = checkFields(scan);
  if (fields != ScanStatus::kOk)
    return fields;

  const double max_hit = std::min(options.max_range, scan.range_max);
  const double clear = options.no_return_clear_range;
  const double mirror = mount.upside_down ? -1.0 : 1.0;
  ScanPoints pts;
  pts.origin = {mount.pose.x, mount.pose.y};
  pts.hits.reserve(scan.ranges.size());
  const double spacing2 = options.match_point_spacing * options.match_point_spacing;
  const bool deskew = sweep_motion.x != 0.0 || sweep_motion.y != 0.0 || sweep_motion.theta != 0.0;
  const double last = static_cast<double>(std::max<size_t>(scan.ranges.size() - 1, 1));
  for (size_t k = 0; k < scan.ranges.size(); ++k) {
    const double r = scan.ranges[k];
    // The laser's pose in the stamp's base frame when it took beam k: the motion
    // over the sweep, interpolated (it is short: one turn of the laser).
    Pose2D m = mount.pose;
    if (deskew) {
      const double f = static_cast<double>(k) / last;
      m = Pose2D(f * sweep_motion.x, f * sweep_motion.y, f * sweep_motion.theta)
              .compose(mount.pose);
    }
    const double a = mirror * beamAngle(scan, k);
    const Point2D dir = {std::cos(a), std::sin(a)};
    // REP 117: +inf (and readings past range_max) mean nothing was seen; NaN, -inf
    // and readings below range_min are errors and say nothing.
    const bool no_return = (std::isinf(r) && r > 0) || (std::isfinite(r) && r > scan.range_max);
    const bool too_far = std::isfinite(r) && r > max_hit && r <= scan.range_max;
    if (no_return || too_far) {
      // A far hit still proves the space before it free, but only up to `clear`.
      const double len = too_far ? std::min(clear, r) : clear;
      if (len > 0.0)
        pts.clear_ends.push_back(m.transform({len * dir.x, len * dir.y}));
      continue;
    }
    if (!std::isfinite(r) || r < scan.range_min) {
      ++pts.invalid_beams;
      continue;
    }
    const Point2D hit = m.transform({r * dir.x, r * dir.y});
    pts.hits.push_back(hit);
    if (spacing2 <= 0.0 || pts.match.empty()) {
      pts.match.push_back(hit);
    } else {
      const Point2D& last = pts.match.back();
      const double dx = hit.x - last.x, dy = hit.y - last.y;
      if (dx * dx + dy * dy >= spacing2)
        pts.match.push_back(hit);
    }
  }
  if (pts.hits.empty() && pts.clear_ends.empty())
    return ScanStatus::kNoValidBeam;
  *out = std::move(pts);
  return ScanStatus::kOk;
}

}  // namespace minor
