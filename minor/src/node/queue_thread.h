// Threads that serve the node's callback queues and its periodic work while
// waking as little as the work needs.
//
// Why not ros::AsyncSpinner, ros::spin() and ros::WallTimer: roscpp's spinners
// wake every 0.1 s when idle, and a WallTimer's callback is handed from the
// timer thread to a spinner's thread, two wakes per tick. On a robot's small
// computer, and under a bag's 100 Hz /clock, those wakes were a visible share
// of the live node's CPU next to the SLAM itself.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

#include <ros/callback_queue.h>

namespace minor {

/// One thread calling the callbacks of one queue, in order, as they come;
/// idle, it wakes every `idle_wake` seconds only to see whether to stop.
/// Owns its thread; the queue must outlive it.
class QueueThread {
 public:
  explicit QueueThread(ros::CallbackQueue* queue, double idle_wake = 0.5);
  ~QueueThread();
  QueueThread(const QueueThread&) = delete;
  QueueThread& operator=(const QueueThread&) = delete;

  /// Returns once the thread has ended (after the callback running now, if any).
  void stop();

 private:
  ros::CallbackQueue* queue_;
  double idle_wake_;
  std::atomic<bool> running_{true};
  std::thread thread_;
};

/// The global queue on the calling thread until ROS shuts down (ros::spin()
/// with a longer idle wake).
void spinGlobalQueue(double idle_wake = 0.5);

/// Calls `work` every `period` seconds of wall time on a thread of its own,
/// the first call one period after construction. A call that overruns its
/// period delays the next one; missed ticks are not made up.
class PeriodicThread {
 public:
  PeriodicThread(double period, std::function<void()> work);
  ~PeriodicThread();
  PeriodicThread(const PeriodicThread&) = delete;
  PeriodicThread& operator=(const PeriodicThread&) = delete;

  /// Returns once the thread has ended; `work` is not called afterwards.
  void stop();

 private:
  void run();

  std::chrono::steady_clock::duration period_;
  std::function<void()> work_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;  // guarded by mutex_
  std::thread thread_;
};

}  // namespace minor
