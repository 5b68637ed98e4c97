// Receives scans: the subscription, the drops by cause (seq gaps, bad stamps,
// paused, processing queue full), and the tf wait (TfWaitQueue) that holds each
// scan until tf can place it. Ready scans come out of next(), oldest first, for
// whoever processes them; nothing here knows what they are used for.
//
// Threads: the scan subscriber, tf's (the receiver owns the TransformListener
// that fills the buffer, so that a tf message and the re-check it causes run on
// one thread, not two woken in turn), the re-checks and the fallback timer all
// run on the receiver's own callback queue and QueueThread (the receive thread).
// next() is the consumer's;
// counts(), baseFrame(), setPaused() and clearReady() may be called from any
// thread. Everything below mutex_ is guarded by it.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "queue_thread.h"
#include "tf_wait_queue.h"

namespace minor {

/// The scans the receiver did not hand on, by cause, and what it holds now.
struct ReceiverCounts {
  size_t received = 0;
  size_t lost_upstream = 0;  // gaps in header.seq: the subscriber's queue or the transport
  TfWaitDrops tf_wait;       // given up waiting for tf, by cause
  size_t queue_full = 0;     // the processing queue was full: the oldest was dropped
  size_t paused = 0;         // arrived while paused
  size_t bad_stamp = 0;      // stamped beyond what tf or the data's clock can take
  size_t waiting = 0;        // waiting for tf now
  size_t queued = 0;         // placed, waiting to be processed
  double scan_rate = 0.0;    // Hz, over the last second or so of wall time
};

class ScanReceiver {
 public:
  using Scan = sensor_msgs::LaserScan::ConstPtr;

  struct Options {
    std::string topic = "scan";
    std::string base_frame, odom_frame;
    bool use_odom = true;
    double odom_wait = 3.0;  // s (data time) for odometry at start
    size_t queue_size = 10;  // placed scans waiting for next()
    TfWaitQueue::Options wait;
  };
  /// Called (receive thread) when the base frame is not in tf and the laser's
  /// parent is taken instead.
  using BaseFrameCallback = std::function<void(const std::string&)>;

  ScanReceiver(ros::NodeHandle nh, tf2_ros::Buffer& tf, const Options& options,
               BaseFrameCallback on_base_frame);
  ~ScanReceiver();
  ScanReceiver(const ScanReceiver&) = delete;
  ScanReceiver& operator=(const ScanReceiver&) = delete;

  /// Waits for the next placed scan; false once stop() was called.
  bool next(Scan* scan);
  /// Stops receiving and wakes next().
  void stop();
  /// Forgets the placed scans not yet taken (a reset).
  void clearReady();
  void setPaused(bool paused) { paused_ = paused; }
  bool paused() const { return paused_; }

  ReceiverCounts counts();
  std::string baseFrame();

 private:
  void onScan(const Scan& scan);
  /// Warns of a frame tf does not know; falls back to the laser's parent frame.
  void checkFrame(const sensor_msgs::LaserScan& scan, const ros::WallTime& wall);
  /// Re-checks the waiting scans against tf (receive thread, mutex_ held).
  void release();
  void onTfChanged();
  void onTimer(const ros::WallTimerEvent&);
  void checkOdometry(bool startup);
  void setFrames(const std::string& base, bool with_odom);
  ros::Time dataNow() const;

  tf2_ros::Buffer& tf_;
  Options options_;
  BaseFrameCallback on_base_frame_;
  ros::CallbackQueue queue_;
  std::unique_ptr<tf2_ros::TransformListener> listener_;
  std::unique_ptr<QueueThread> queue_thread_;
  ros::Subscriber sub_;
  ros::WallTimer timer_;
  boost::signals2::connection tf_changed_;
  std::atomic<bool> check_posted_{false};
  std::atomic<size_t> waiting_{0};
  std::atomic<bool> paused_{false};

  std::mutex mutex_;
  std::condition_variable ready_cv_;
  TfWaitQueue wait_;           // GUARDED_BY(mutex_)
  std::deque<Scan> ready_;     // GUARDED_BY(mutex_)
  bool stopped_ = false;       // GUARDED_BY(mutex_)
  ReceiverCounts counts_;      // GUARDED_BY(mutex_)
  uint32_t last_seq_ = 0;      // GUARDED_BY(mutex_)
  bool have_seq_ = false;      // GUARDED_BY(mutex_)
  ros::Time newest_stamp_;     // GUARDED_BY(mutex_): the data's clock
  ros::Time first_stamp_;      // GUARDED_BY(mutex_)
  bool placed_any_ = false;    // GUARDED_BY(mutex_): a scan has left the tf wait
  bool odom_decided_ = false;  // GUARDED_BY(mutex_)
  bool odom_seen_ = false;     // GUARDED_BY(mutex_)
  bool base_checked_ = false;  // GUARDED_BY(mutex_)
  ros::WallTime first_scan_wall_, last_odom_check_, warned_bad_stamp_;  // GUARDED_BY(mutex_)
  ros::WallTime rate_start_;                                            // GUARDED_BY(mutex_)
  size_t rate_count_ = 0;                                               // GUARDED_BY(mutex_)
};

}  // namespace minor
