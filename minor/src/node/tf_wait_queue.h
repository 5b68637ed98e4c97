// Scans waiting for their transforms, in stamp order, in place of
// tf2_ros::MessageFilter. A scan leaves as soon as tf can place it (re-checked
// whenever tf advances), and is given up only by the data's own clock: when tf
// for its frames has moved past its sweep and still cannot place it, or when the
// data's clock is far past its stamp. How long a busy machine takes to deliver
// tf does not matter.
//
// Not thread-safe: its owner (ScanReceiver) calls it under one lock. ROS-free but
// for the message type and tf2's buffer, so that it is tested with a BufferCore
// filled by hand.
#pragma once

#include <deque>
#include <string>
#include <vector>

#include <ros/time.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/buffer_core.h>

namespace minor {

/// Why a scan left the queue without its transforms.
enum class TfGiveUp {
  kBeforeTf,  // older than the oldest tf held (a scan in flight when the node started)
  kTfPassed,  // tf for its frames moved past its sweep and still cannot place it
  kTooOld,    // the data's clock is tf_wait_max_age past its stamp
  kOverflow,  // the queue held its capacity: the oldest went
};

/// The scans given up so far, by cause.
struct TfWaitDrops {
  size_t before_tf = 0, tf_passed = 0, too_old = 0, overflow = 0;
  size_t total() const { return before_tf + tf_passed + too_old + overflow; }
};

/// The frames a scan needs: its own to `base`, and `odom` -> `base` when odometry is used.
struct TfWaitFrames {
  std::string base, odom;
  bool with_odom = false;
};

class TfWaitQueue {
 public:
  using Scan = sensor_msgs::LaserScan::ConstPtr;

  struct Options {
    double max_age = 5.0;    // s (data time)
    double tolerance = 0.5;  // s (data time)
    double sweep_grace =
        0.2;  // s (wall): how long a placed scan waits for odometry at its sweep end
    size_t capacity = 1000;
  };

  explicit TfWaitQueue(const Options& options) : options_(options) {}
  TfWaitQueue(const TfWaitQueue&) = delete;
  TfWaitQueue& operator=(const TfWaitQueue&) = delete;

  /// The frames waited for; the scans waiting are checked against the new ones.
  void setFrames(const TfWaitFrames& frames) { frames_ = frames; }
  const TfWaitFrames& frames() const { return frames_; }

  /// Queues a scan in stamp order. At capacity the oldest is given up.
  void add(const Scan& scan);

  /// Hands `ready` every scan tf can now place, oldest first, and gives up on
  /// those that may wait no longer. `data_now` is the data's clock (zero when
  /// unknown: nothing ages), `wall_now` in seconds only paces the sweep-end wait.
  /// A scan waits behind an older one, so that they leave in stamp order.
  void update(const tf2::BufferCore& tf, const ros::Time& data_now, double wall_now,
              std::vector<Scan>* ready);

  /// Gives up on every scan waiting (counted as tf_passed: it would never be placed).
  void clear();

  size_t size() const { return waiting_.size(); }
  bool empty() const { return waiting_.empty(); }
  const TfWaitDrops& drops() const { return drops_; }
  /// The cause and the stamp of the last give-up, for the owner's (rate-limited) log.
  TfGiveUp lastGiveUp() const { return last_give_up_; }
  ros::Time lastGiveUpStamp() const { return last_give_up_stamp_; }
  /// The oldest scan waiting (null when none).
  Scan front() const { return waiting_.empty() ? Scan() : waiting_.front().scan; }

 private:
  struct Waiting {
    Scan scan;
    double placed_wall = -1.0;  // when tf first placed it at its stamp (s, wall)
  };
  enum class Verdict { kReady, kWait, kGiveUp };
  Verdict check(const tf2::BufferCore& tf, const ros::Time& data_now, double wall_now, Waiting* w,
                TfGiveUp* why) const;
  void giveUp(TfGiveUp why, const ros::Time& stamp);

  Options options_;
  TfWaitFrames frames_;
  std::deque<Waiting> waiting_;
  TfWaitDrops drops_;
  TfGiveUp last_give_up_ = TfGiveUp::kTfPassed;
  ros::Time last_give_up_stamp_;
};

/// The newest time at which tf can give target <- source (zero when the chain is
/// all static); false when it cannot give it at all.
bool latestCommonTime(const tf2::BufferCore& tf, const std::string& target,
                      const std::string& source, ros::Time* time);

}  // namespace minor
