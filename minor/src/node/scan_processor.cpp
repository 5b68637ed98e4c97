#include "scan_processor.h"

#include <cmath>

#include <tf2/exceptions.h>

#include "msg_conversion.h"

namespace minor {

ScanProcessor::ScanProcessor(const NodeParams& params)
    : params_(params), mapper_(params.slam), using_odom_(params.slam.use_odom) {}

void ScanProcessor::reset() {
  mapper_.reset();
  last_stamp_ = -1.0;
}

ros::Time ScanProcessor::sweepEnd(const sensor_msgs::LaserScan& scan) {
  const double beams = scan.ranges.empty() ? 0.0 : static_cast<double>(scan.ranges.size() - 1);
  const double span = std::isfinite(scan.time_increment) ? scan.time_increment * beams : 0.0;
  // Sweeps longer than a second are not a spinning laser; treat them as instant.
  return scan.header.stamp + ros::Duration(span > 0.0 && span < 1.0 ? span : 0.0);
}

Pose2D ScanProcessor::sweepMotion(const sensor_msgs::LaserScan& scan, const tf2::BufferCore& tf,
                                  const std::optional<Pose2D>& odom) const {
  const ros::Time end = sweepEnd(scan);
  if (end == scan.header.stamp)
    return Pose2D();
  // Only odometry deskews: deskewing with the filter's own velocity estimate feeds
  // its errors back into the next scan and oscillates.
  if (!odom)
    return Pose2D();
  try {
    const Pose2D at_end = poseFromTransform(
        tf.lookupTransform(params_.odom_frame, params_.base_frame, end).transform);
    return odom->between(at_end);
  } catch (const tf2::TransformException&) {
    return Pose2D();  // odometry not there yet for the sweep's end
  }
}

ScanProcessor::Outcome ScanProcessor::process(const sensor_msgs::LaserScan& scan,
                                              const tf2::BufferCore& tf) {
  message_.clear();
  const double stamp = scan.header.stamp.toSec();
  if (last_stamp_ >= 0.0 && stamp < last_stamp_) {
    if (stamp < last_stamp_ - 1.0) {
      // Start over, and with this very scan: it is the first of the new run.
      const std::string jump = "time went backwards by " + std::to_string(last_stamp_ - stamp) +
                               " s (bag restarted?); the map was reset";
      reset();
      const Outcome after = process(scan, tf);
      message_ = after == Outcome::kProcessed ? jump : jump + "; then " + message_;
      return after == Outcome::kProcessed ? Outcome::kTimeJump : after;
    }
    message_ = "scan older than the last processed one; dropped";
    return Outcome::kOutOfOrder;
  }

  const ros::Time t = scan.header.stamp;
  geometry_msgs::TransformStamped base_to_laser;
  try {
    base_to_laser = tf.lookupTransform(params_.base_frame, scan.header.frame_id, t);
  } catch (const tf2::TransformException& e) {
    message_ = "no transform from " + params_.base_frame + " to scan frame '" +
               scan.header.frame_id + "': " + e.what();
    return Outcome::kNoTransform;
  }

  std::optional<Pose2D> odom;
  if (params_.slam.use_odom) {
    try {
      odom = poseFromTransform(
          tf.lookupTransform(params_.odom_frame, params_.base_frame, t).transform);
      using_odom_ = true;
    } catch (const tf2::TransformException& e) {
      if (tf._frameExists(params_.odom_frame)) {
        message_ = "no transform from " + params_.odom_frame + " to " + params_.base_frame +
                   " at the scan stamp: " + e.what();
        return Outcome::kNoTransform;
      }
      using_odom_ = false;  // no odometry at all: map on scans alone
    }
  }

  ScanInput input{stamp, {}, odom};
  const ScanStatus status =
      convertScan(fromMsg(scan), mountFromTransform(base_to_laser.transform), params_.slam.scan,
                  &input.points, sweepMotion(scan, tf, odom));
  if (status != ScanStatus::kOk) {
    message_ = std::string("scan rejected: ") + toString(status);
    return Outcome::kRejected;
  }
  last_stamp_ = stamp;
  return mapper_.addScan(std::move(input)) == Mapper::Outcome::kUpdated ? Outcome::kProcessed
                                                                        : Outcome::kSkipped;
}

}  // namespace minor
