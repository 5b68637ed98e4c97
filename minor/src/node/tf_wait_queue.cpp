#include "tf_wait_queue.h"

#include <iterator>

#include <tf2/exceptions.h>

#include "scan_processor.h"

namespace minor {

bool latestCommonTime(const tf2::BufferCore& tf, const std::string& target,
                      const std::string& source, ros::Time* time) {
  try {
    *time = tf.lookupTransform(target, source, ros::Time(0)).header.stamp;
    return true;
  } catch (const tf2::TransformException&) {
    return false;
  }
}

void TfWaitQueue::add(const Scan& scan) {
  auto at = waiting_.end();
  while (at != waiting_.begin() && std::prev(at)->scan->header.stamp > scan->header.stamp)
    --at;
  waiting_.insert(at, Waiting{scan});
  while (waiting_.size() > options_.capacity) {
    giveUp(TfGiveUp::kOverflow, waiting_.front().scan->header.stamp);
    waiting_.pop_front();
  }
}

void TfWaitQueue::giveUp(TfGiveUp why, const ros::Time& stamp) {
  last_give_up_ = why;
  last_give_up_stamp_ = stamp;
  switch (why) {
    case TfGiveUp::kBeforeTf:
      ++drops_.before_tf;
      break;
    case TfGiveUp::kTfPassed:
      ++drops_.tf_passed;
      break;
    case TfGiveUp::kTooOld:
      ++drops_.too_old;
      break;
    case TfGiveUp::kOverflow:
      ++drops_.overflow;
      break;
  }
}

TfWaitQueue::Verdict TfWaitQueue::check(const tf2::BufferCore& tf, const ros::Time& data_now,
                                        double wall_now, Waiting* w, TfGiveUp* why) const {
  const sensor_msgs::LaserScan& scan = *w->scan;
  const ros::Time stamp = scan.header.stamp;
  const ros::Time end = ScanProcessor::sweepEnd(scan);
  const bool odom = frames_.with_odom;
  std::string error;
  const bool placed = tf.canTransform(frames_.base, scan.header.frame_id, stamp, &error) &&
                      (!odom || tf.canTransform(frames_.odom, frames_.base, stamp, &error));
  if (placed) {
    // Deskewing wants odometry at the sweep's end too, which may trail the stamp;
    // after a bag's last scan it never comes, hence the short wall-time grace.
    if (!odom || end == stamp || tf.canTransform(frames_.odom, frames_.base, end))
      return Verdict::kReady;
    if (w->placed_wall < 0.0)
      w->placed_wall = wall_now;
    return wall_now - w->placed_wall >= options_.sweep_grace ? Verdict::kReady : Verdict::kWait;
  }
  // tf moved on past the sweep but cannot place it: older than the buffer, or a
  // hole in the chain. It never will.
  const ros::Duration tolerance(options_.tolerance);
  ros::Time latest;
  bool passed = latestCommonTime(tf, frames_.base, scan.header.frame_id, &latest) &&
                !latest.isZero() && latest > end + tolerance;
  if (!passed && odom && latestCommonTime(tf, frames_.odom, frames_.base, &latest))
    passed = !latest.isZero() && latest > end + tolerance;
  if (passed) {
    *why = error.find("into the past") != std::string::npos ? TfGiveUp::kBeforeTf
                                                            : TfGiveUp::kTfPassed;
    return Verdict::kGiveUp;
  }
  if (!data_now.isZero() && data_now > stamp + ros::Duration(options_.max_age)) {
    *why = TfGiveUp::kTooOld;
    return Verdict::kGiveUp;
  }
  return Verdict::kWait;
}

void TfWaitQueue::update(const tf2::BufferCore& tf, const ros::Time& data_now, double wall_now,
                         std::vector<Scan>* ready) {
  while (!waiting_.empty()) {
    TfGiveUp why = TfGiveUp::kTfPassed;
    const Verdict v = check(tf, data_now, wall_now, &waiting_.front(), &why);
    if (v == Verdict::kWait)
      return;
    if (v == Verdict::kReady)
      ready->push_back(waiting_.front().scan);
    else
      giveUp(why, waiting_.front().scan->header.stamp);
    waiting_.pop_front();
  }
}

void TfWaitQueue::clear() {
  for (const Waiting& w : waiting_)
    giveUp(TfGiveUp::kTfPassed, w.scan->header.stamp);
  waiting_.clear();
}

}  // namespace minor
