// Turns LaserScan messages plus tf into the mapper's input: every scan is
// converted here, once. Shared by the live node and the offline runner so that
// both behave identically.
#pragma once

#include <optional>
#include <string>

#include <sensor_msgs/LaserScan.h>
#include <tf2/buffer_core.h>

#include "minor/mapper.h"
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

  Mapper& mapper() { return mapper_; }
  const Mapper& mapper() const { return mapper_; }
  const ParticleFilter& filter() const { return mapper_.filter(); }
  const NodeParams& params() const { return params_; }

  /// True while odometry is in use (use_odom and the odom frame exists).
  bool usingOdom() const { return using_odom_; }
  /// map->odom from the best particle (map->base when no odometry is used).
  Pose2D mapToOdom() const { return mapper_.mapToOdom(); }

  void reset();

  /// The end of a scan's sweep: its stamp plus (beams - 1) * time_increment.
  static ros::Time sweepEnd(const sensor_msgs::LaserScan& scan);

 private:
  Pose2D sweepMotion(const sensor_msgs::LaserScan& scan, const tf2::BufferCore& tf,
                     const std::optional<Pose2D>& odom) const;

  NodeParams params_;
  Mapper mapper_;
  double last_stamp_ = -1.0;
  bool using_odom_ = false;
  std::string message_;
};

}  // namespace minor
