// Turns LaserScan messages plus tf into the mapper's input: every scan is
// validated and converted here, once. Shared by the live node and the offline
// runner so that both behave identically.
#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <string>

#include <sensor_msgs/LaserScan.h>
#include <tf2/buffer_core.h>

#include "minor/mapper.h"
#include "minor/resume_localization.h"
#include "slam_params.h"
#include "slam_state_io.h"

namespace minor {

/// What happened to the scans given to the processor, by cause.
struct ScanCounts {
  size_t processed = 0;   // updated the filter
  size_t gated = 0;       // too little travel since the last update
  size_t rejected = 0;    // malformed
  size_t no_tf = 0;       // no transform at the stamp
  size_t stale = 0;       // older than the last processed scan, dropped
  size_t odom_jumps = 0;  // implausible odometry, dropped
  size_t time_jumps = 0;  // resets because time went back
};

class ScanProcessor {
 public:
  enum class Outcome {
    kProcessed,    // the filter was updated
    kSkipped,      // too little travel since the last update
    kRejected,     // malformed scan; see message()
    kNoTransform,  // base->laser (or odom->base) unknown at the stamp
    kTimeJump,     // time went back: the map was reset, then given this scan
    kStale,        // older than the last processed scan: dropped
    kHeld,         // older, and held as possible evidence that time went back
    kOdomJump,     // odometry moved implausibly far: dropped, odometry re-anchored
    kLocalizing,   // a resume is finding the robot in the loaded map: held, mapped once found
  };

  /// Who drives the processor. Live (the node): time going back is learnt from
  /// the ROS clock (noteClockJump), and loop closure never makes a scan wait.
  /// Offline: several consecutive scans older than the last are a bag played
  /// again, and each loop-closure result is awaited at the update it is due, so
  /// that every run on the same data gives the same map.
  enum class Mode { kLive, kOffline };

  ScanProcessor(const NodeParams& params, Mode mode);

  Outcome process(const sensor_msgs::LaserScan& scan, const tf2::BufferCore& tf);

  /// The ROS clock went back: the next scan older than the last one starts a new map.
  void noteClockJump() { clock_jumped_ = true; }

  /// Why the last scan was not processed, for the caller's (rate-limited) log.
  const std::string& message() const { return message_; }
  const ScanCounts& counts() const { return counts_; }

  Mapper& mapper() { return mapper_; }
  const Mapper& mapper() const { return mapper_; }
  const ParticleFilter& filter() const { return mapper_.filter(); }
  const NodeParams& params() const { return params_; }
  /// The base frame chosen when the configured one is not in tf (see baseFrameFallback).
  void setBaseFrame(const std::string& frame) { params_.base_frame = frame; }

  /// True while odometry is in use (use_odom and odom is an ancestor of the base).
  bool usingOdom() const { return using_odom_; }
  /// map->odom from the best particle (map->base when no odometry is used).
  Pose2D mapToOdom() const { return mapper_.mapToOdom(); }

  /// Resumes mapping from `source` (which must outlive the processor). With
  /// `initial_pose` the robot is taken to stand there at the next scan
  /// (Mapper::restore). Without, it is first placed in the loaded map
  /// (ResumeLocalization, by params.resume_check_pose): scans are held until then
  /// (kLocalizing), then the mapper is restored at the pose found and given them
  /// in order. False, with the reason, when the state cannot be continued.
  bool resume(const ResumeSource& source, const std::optional<Pose2D>& initial_pose,
              std::string* error);
  /// True while a resume is still finding the robot (no map to show yet).
  bool localizing() const { return resume_search_ && !resume_search_->placed(); }
  /// How the last resume placed the robot (or that it is searching); "" when the
  /// resume was given its pose.
  std::string resumePlacement() const {
    return resume_search_ ? describePlacement(*resume_search_) : std::string();
  }

  void reset();

  /// The end of a scan's sweep: its stamp plus (beams - 1) * time_increment.
  static ros::Time sweepEnd(const sensor_msgs::LaserScan& scan);

 private:
  Outcome processInOrder(const sensor_msgs::LaserScan& scan, const LaserScan& fields,
                         const tf2::BufferCore& tf);
  Outcome startOver(const sensor_msgs::LaserScan& scan, const tf2::BufferCore& tf, double back);
  /// Counts what the mapper did with a scan and says so.
  Outcome mapped(Mapper::Outcome outcome);
  /// The resume's robot was just placed: restores the mapper there and maps the held scans.
  Outcome mapHeldScans();

  NodeParams params_;
  Mode mode_;
  Mapper mapper_;
  double last_stamp_ = -1.0;
  bool using_odom_ = false;
  bool clock_jumped_ = false;
  std::deque<sensor_msgs::LaserScan> held_;  // kFromStamps: the scans that went back
  std::string message_;
  ScanCounts counts_;
  const ResumeSource* resume_source_ = nullptr;
  std::unique_ptr<ResumeLocalization> resume_search_;
};

/// When `base_frame` is not in tf but the laser's frame has a parent, that
/// parent, and a message saying so (bags name their base frame as they like).
std::optional<std::string> baseFrameFallback(const tf2::BufferCore& tf,
                                             const std::string& base_frame,
                                             const std::string& scan_frame, std::string* message);

/// True when `ancestor` is `frame` or above it in the tf tree.
bool isAncestor(const tf2::BufferCore& tf, const std::string& ancestor, const std::string& frame);

/// The base's motion over a scan's sweep by odometry: from `odom_at_stamp` (the
/// base in `odom_frame` at the stamp) to the base at the sweep's end, in the base
/// frame at the stamp. Identity when the scan has no timing, tf has no odometry for
/// the sweep's end yet, or the odometry moves faster than `slam`'s max_odom_speed /
/// max_odom_turn_rate allow. Mapping and localization deskew with it alike.
Pose2D sweepMotion(const sensor_msgs::LaserScan& scan, const tf2::BufferCore& tf,
                   const std::string& odom_frame, const std::string& base_frame,
                   const Pose2D& odom_at_stamp, const SlamOptions& slam);

}  // namespace minor
