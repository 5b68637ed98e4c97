// Turns LaserScan messages plus tf into particle-filter updates. Shared by the
// live node and the offline bag runner so that both behave identically.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <sensor_msgs/LaserScan.h>
#include <tf2/buffer_core.h>

#include "minor/dense_trajectory.h"
#include "minor/particle_filter.h"
#include "slam_params.h"

namespace minor {

class ScanProcessor {
 public:
  enum class Outcome {
    kProcessed,    // the filter was updated
    kSkipped,      // too little travel since the last update
    kRejected,     // malformed scan; see message()
    kNoTransform,  // base->laser (or odom->base) unknown at the stamp
    kTimeJump,     // the clock went backwards: the filter was reset, then given this scan
    kOutOfOrder,   // older than the last processed scan, dropped
  };

  explicit ScanProcessor(const NodeParams& params);

  Outcome process(const sensor_msgs::LaserScan& scan, const tf2::BufferCore& tf);

  /// Why the last scan was not processed, for the caller's (rate-limited) log.
  const std::string& message() const { return message_; }
  const UpdateResult& lastUpdate() const { return last_update_; }
  /// With track_skipped_scans, scans skipped by the travel gate are matched on
  /// the best particle's map (TrackedMotion). Skipped scans wait and are matched together, in
  /// parallel, just before the next update changes the maps (or at flushTracking()).
  void flushTracking();
  /// The tracked scans so far, oldest first; the list is emptied.
  std::vector<TrackedMotion> takeTracked();

  ParticleFilter& filter() { return filter_; }
  const ParticleFilter& filter() const { return filter_; }
  const NodeParams& params() const { return params_; }

  /// True while odometry is in use (use_odom and the odom frame exists).
  bool usingOdom() const { return using_odom_; }
  /// map->odom from the best particle (map->base when no odometry is used).
  Pose2D mapToOdom() const { return map_to_odom_; }
  double lastStamp() const { return last_stamp_; }

  void reset();

  /// The end of a scan's sweep: its stamp plus (beams - 1) * time_increment.
  static ros::Time sweepEnd(const sensor_msgs::LaserScan& scan);

 private:
  Pose2D sweepMotion(const sensor_msgs::LaserScan& scan, const tf2::BufferCore& tf,
                     const std::optional<Pose2D>& odom) const;

  NodeParams params_;
  ParticleFilter filter_;
  Pose2D map_to_odom_;
  std::optional<Pose2D> last_update_odom_;
  double last_stamp_ = -1.0;
  bool using_odom_ = false;
  std::string message_;
  UpdateResult last_update_;
  std::vector<ParticleFilter::TrackRequest> pending_tracks_;
  std::vector<TrackedMotion> tracked_;
};

}  // namespace minor
