#include "scan_processor.h"

#include <cmath>
#include <cstdio>

#include <tf2/exceptions.h>

#include "msg_conversion.h"

namespace minor {

namespace {

// Going back by more than this may be a new run; less is only out of order.
constexpr double kJumpBack = 1.0;  // s
// With kFromStamps: this many consecutive scans that went back, in order and
// close together, are a new run (one stale scan is not).
constexpr size_t kJumpEvidence = 5;
constexpr double kHeldMaxGap = 5.0;  // s between consecutive held scans
// Slack over the odometry speed limits within one sweep.
constexpr double kSweepSlackXy = 0.05;     // m
constexpr double kSweepSlackTheta = 0.05;  // rad

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3f", s);
  return buf;
}

}  // namespace

std::optional<std::string> baseFrameFallback(const tf2::BufferCore& tf,
                                             const std::string& base_frame,
                                             const std::string& scan_frame, std::string* message) {
  std::string parent;
  if (tf._frameExists(base_frame) || !tf._getParent(scan_frame, ros::Time(0), parent) ||
      parent.empty())
    return std::nullopt;
  *message = "base_frame '" + base_frame + "' is not in tf; using '" + parent +
             "', the scan frame's parent";
  return parent;
}

bool isAncestor(const tf2::BufferCore& tf, const std::string& ancestor, const std::string& frame) {
  std::string f = frame;
  for (int depth = 0; depth < 100; ++depth) {  // tf2 itself refuses deeper trees
    if (f == ancestor)
      return true;
    std::string parent;
    if (!tf._getParent(f, ros::Time(0), parent) || parent.empty())
      return false;
    f = parent;
  }
  return false;
}

ScanProcessor::ScanProcessor(const NodeParams& params, Mode mode)
    : params_(params),
      mode_(mode),
      mapper_(params.slam, mode == Mode::kLive),
      using_odom_(params.slam.use_odom) {}

bool ScanProcessor::resume(const ResumeSource& source, const std::optional<Pose2D>& initial_pose,
                           std::string* error) {
  resume_search_.reset();
  // Restored at once, so that the loaded map is there to show while the robot
  // is searched for; restored again at the pose the search finds.
  if (!resumeMapper(source, initial_pose, &mapper_, error))
    return false;
  if (initial_pose)
    return true;
  ResumeLocalizationOptions o;
  o.localizer = localizerOptions(params_.slam);
  o.check_saved_pose = params_.resume_check_pose;
  o.min_fit = o.localizer.global.min_fine_score;
  resume_source_ = &source;
  resume_search_ = std::make_unique<ResumeLocalization>(source.state, o, params_.slam.use_odom);
  return true;
}

ScanProcessor::Outcome ScanProcessor::mapHeldScans() {
  std::string error;
  if (resume_search_->startPose() &&
      !resumeMapper(*resume_source_, resume_search_->startPose(), &mapper_, &error))
    message_ = error;  // cannot be: the same state was restored at resume()
  Outcome last = Outcome::kProcessed;
  for (ScanInput& scan : resume_search_->takeScans())
    last = mapped(mapper_.addScan(std::move(scan)));
  return last;
}

void ScanProcessor::reset() {
  mapper_.reset();
  resume_search_.reset();
  last_stamp_ = -1.0;
  held_.clear();
}

ros::Time ScanProcessor::sweepEnd(const sensor_msgs::LaserScan& scan) {
  const double beams = scan.ranges.empty() ? 0.0 : static_cast<double>(scan.ranges.size() - 1);
  const double span = std::isfinite(scan.time_increment) ? scan.time_increment * beams : 0.0;
  // Sweeps longer than a second are not a spinning laser; treat them as instant.
  return scan.header.stamp + ros::Duration(span > 0.0 && span < 1.0 ? span : 0.0);
}

ScanProcessor::Outcome ScanProcessor::startOver(const sensor_msgs::LaserScan& scan,
                                                const tf2::BufferCore& tf, double back) {
  const std::string jump =
      "time went backwards by " + seconds(back) + " s (bag restarted?); the map was reset";
  reset();
  ++counts_.time_jumps;
  const Outcome after = processInOrder(scan, fromMsg(scan), tf);
  message_ = after == Outcome::kProcessed ? jump : jump + "; then " + message_;
  return after == Outcome::kProcessed ? Outcome::kTimeJump : after;
}

ScanProcessor::Outcome ScanProcessor::process(const sensor_msgs::LaserScan& scan,
                                              const tf2::BufferCore& tf) {
  message_.clear();
  const double stamp = scan.header.stamp.toSec();
  if (scan.header.stamp.isZero()) {
    // tf reads a stamp of zero as "the latest": nothing about this scan is known.
    ++counts_.rejected;
    message_ = "scan rejected: its stamp is zero";
    return Outcome::kRejected;
  }
  // Malformed is malformed whatever its stamp and whatever the travel gate says.
  const LaserScan fields = fromMsg(scan);
  const ScanStatus status = validateScan(fields, params_.slam.scan);
  if (status != ScanStatus::kOk) {
    ++counts_.rejected;
    message_ = std::string("scan rejected: ") + toString(status);
    return Outcome::kRejected;
  }
  if (last_stamp_ < 0.0 || stamp > last_stamp_) {
    if (!held_.empty()) {
      // The scans held as evidence of a jump were stale ones after all.
      counts_.stale += held_.size();
      held_.clear();
    }
    return processInOrder(scan, fields, tf);
  }

  const double back = last_stamp_ - stamp;
  if (back > kJumpBack && mode_ == Mode::kLive && clock_jumped_) {
    clock_jumped_ = false;
    return startOver(scan, tf, back);
  }
  if (back > kJumpBack && mode_ == Mode::kOffline) {
    const bool follows = !held_.empty() && stamp > held_.back().header.stamp.toSec() &&
                         stamp - held_.back().header.stamp.toSec() <= kHeldMaxGap;
    if (!held_.empty() && !follows) {
      counts_.stale += held_.size();
      held_.clear();
    }
    held_.push_back(scan);
    if (held_.size() < kJumpEvidence) {
      message_ = "scan stamped " + seconds(back) + " s before the last processed one; held";
      return Outcome::kHeld;
    }
    // A new run: start over with the scans held, in order.
    std::deque<sensor_msgs::LaserScan> run;
    run.swap(held_);
    const double first_back = last_stamp_ - run.front().header.stamp.toSec();
    startOver(run.front(), tf, first_back);
    const std::string jump_message = message_;
    for (size_t i = 1; i < run.size(); ++i)
      processInOrder(run[i], fromMsg(run[i]), tf);
    message_ = jump_message;
    return Outcome::kTimeJump;
  }
  ++counts_.stale;
  message_ = "scan stamped " + seconds(back) +
             " s before the last processed one; dropped (a stale scan does not reset the map)";
  return Outcome::kStale;
}

ScanProcessor::Outcome ScanProcessor::processInOrder(const sensor_msgs::LaserScan& scan,
                                                     const LaserScan& fields,
                                                     const tf2::BufferCore& tf) {
  const ros::Time t = scan.header.stamp;
  const double stamp = t.toSec();
  geometry_msgs::TransformStamped base_to_laser;
  try {
    base_to_laser = tf.lookupTransform(params_.base_frame, scan.header.frame_id, t);
  } catch (const tf2::TransformException& e) {
    ++counts_.no_tf;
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
      // No odometry at all (odom not above the base in the tree; the frame may
      // exist only as our own map->odom): map on scans alone.
      if (isAncestor(tf, params_.odom_frame, params_.base_frame)) {
        ++counts_.no_tf;
        message_ = "no transform from " + params_.odom_frame + " to " + params_.base_frame +
                   " at the scan stamp: " + e.what();
        return Outcome::kNoTransform;
      }
      using_odom_ = false;
    }
  }

  ScanInput input{stamp, {}, odom};
  const ScanStatus status = convertScan(
      fields, mountFromTransform(base_to_laser.transform), params_.slam.scan, &input.points,
      odom ? sweepMotion(scan, tf, params_.odom_frame, params_.base_frame, *odom,
                         params_.slam)
           : Pose2D());  // only odometry deskews: the filter's own velocity
                         // feeds its errors back into the next scan
  if (status != ScanStatus::kOk) {
    ++counts_.rejected;
    message_ = std::string("scan rejected: ") + toString(status);
    return Outcome::kRejected;
  }
  last_stamp_ = stamp;
  if (resume_search_ && !resume_search_->placed()) {
    if (resume_search_->addScan(input))
      return mapHeldScans();
    message_ = describePlacement(*resume_search_);
    return Outcome::kLocalizing;
  }
  return mapped(mapper_.addScan(std::move(input)));
}

ScanProcessor::Outcome ScanProcessor::mapped(Mapper::Outcome outcome) {
  switch (outcome) {
    case Mapper::Outcome::kUpdated:
      ++counts_.processed;
      return Outcome::kProcessed;
    case Mapper::Outcome::kGated:
      ++counts_.gated;
      return Outcome::kSkipped;
    case Mapper::Outcome::kHeld:  // taken behind a late loop-closure result
      ++counts_.processed;
      return Outcome::kProcessed;
    case Mapper::Outcome::kOdomJump: {
      ++counts_.odom_jumps;
      const Pose2D j = mapper_.lastOdomJump();
      char buf[160];
      std::snprintf(buf, sizeof(buf),
                    "odometry jumped %.2f m and %.2f rad since the last scan; scan dropped and "
                    "odometry re-anchored",
                    std::hypot(j.x, j.y), std::abs(j.theta));
      message_ = buf;
      return Outcome::kOdomJump;
    }
  }
  return Outcome::kProcessed;
}

Pose2D sweepMotion(const sensor_msgs::LaserScan& scan, const tf2::BufferCore& tf,
                   const std::string& odom_frame, const std::string& base_frame,
                   const Pose2D& odom_at_stamp, const SlamOptions& slam) {
  const ros::Time end = ScanProcessor::sweepEnd(scan);
  if (end == scan.header.stamp)
    return Pose2D();
  try {
    const Pose2D at_end =
        poseFromTransform(tf.lookupTransform(odom_frame, base_frame, end).transform);
    const Pose2D sweep = odom_at_stamp.between(at_end);
    // Odometry that jumps during the sweep would spread the scan along the jump:
    // the same plausibility as between scans (the jump itself is caught there).
    const double dt = (end - scan.header.stamp).toSec();
    if (std::hypot(sweep.x, sweep.y) > slam.max_odom_speed * dt + kSweepSlackXy ||
        std::abs(sweep.theta) > slam.max_odom_turn_rate * dt + kSweepSlackTheta)
      return Pose2D();
    return sweep;
  } catch (const tf2::TransformException&) {
    return Pose2D();  // odometry not there yet for the sweep's end
  }
}

}  // namespace minor
