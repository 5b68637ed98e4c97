#include "minor/mapper.h"

#include <cmath>
#include <utility>

namespace minor {

Mapper::Mapper(const SlamOptions& options) : filter_(options) {}

void Mapper::reset() {
  filter_.reset();
  last_update_ = UpdateResult();
  map_to_odom_ = Pose2D();
  last_update_odom_.reset();
  records_.clear();
  pending_tracks_.clear();
  tracked_.clear();
}

Mapper::Outcome Mapper::addScan(ScanInput scan) {
  const SlamOptions& o = filter_.options();
  if (!o.use_odom)
    scan.odom.reset();
  if (scan.odom && last_update_odom_ && filter_.initialized()) {
    const Pose2D d = last_update_odom_->between(*scan.odom);
    const bool moved = std::hypot(d.x, d.y) >= o.minimum_travel_distance ||
                       std::abs(d.theta) >= o.minimum_travel_heading;
    if (!moved) {
      records_.push_back({scan.stamp, scan.odom, false});
      if (o.track_skipped_scans)
        pending_tracks_.push_back({scan.stamp, *scan.odom, std::move(scan.points)});
      return Outcome::kGated;
    }
  }

  flushTracking();
  last_update_ = filter_.addPoints(scan.points, scan.stamp, scan.odom);
  records_.push_back({scan.stamp, scan.odom, true});
  if (scan.odom)
    last_update_odom_ = scan.odom;
  const Pose2D best = filter_.bestPose();
  map_to_odom_ = scan.odom ? best.compose(scan.odom->inverse()) : best;
  return Outcome::kUpdated;
}

void Mapper::flushTracking() {
  if (pending_tracks_.empty())
    return;
  const std::vector<std::optional<Pose2D>> poses = filter_.track(pending_tracks_);
  const Pose2D anchor = filter_.bestPose();
  for (size_t i = 0; i < poses.size(); ++i)
    if (poses[i])
      tracked_.push_back({pending_tracks_[i].stamp, anchor.between(*poses[i])});
  pending_tracks_.clear();
}

std::vector<StampedPose> Mapper::trajectory() {
  flushTracking();
  std::vector<ScanStamp> scans = records_;
  spliceTracked(tracked_, &scans);
  return denseTrajectory(scans, filter_.bestTrajectory());
}

}  // namespace minor
