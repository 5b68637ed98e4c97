#include "queue_thread.h"

#include <algorithm>

#include <ros/ros.h>
#include <boost/make_shared.hpp>

namespace minor {
namespace {

// Queued by stop(): wakes the thread at once instead of at its next idle wake.
class WakeUp : public ros::CallbackInterface {
 public:
  CallResult call() override { return Success; }
};

}  // namespace

QueueThread::QueueThread(ros::CallbackQueue* queue, double idle_wake)
    : queue_(queue), idle_wake_(std::max(idle_wake, 0.01)) {
  // Not ros::ok(): the owner stops it, after ROS has shut down too.
  thread_ = std::thread([this] {
    while (running_) {
      if (queue_->isEnabled())
        queue_->callAvailable(ros::WallDuration(idle_wake_));
      else  // a disabled queue returns at once
        ros::WallDuration(idle_wake_).sleep();
    }
  });
}

QueueThread::~QueueThread() {
  stop();
}

void QueueThread::stop() {
  if (!thread_.joinable())
    return;
  running_ = false;
  queue_->addCallback(boost::make_shared<WakeUp>());
  thread_.join();
}

void spinGlobalQueue(double idle_wake) {
  ros::CallbackQueue* queue = ros::getGlobalCallbackQueue();
  while (ros::ok())
    queue->callAvailable(ros::WallDuration(std::max(idle_wake, 0.01)));
}

PeriodicThread::PeriodicThread(double period, std::function<void()> work)
    : period_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(std::max(period, 1e-3)))),
      work_(std::move(work)) {
  thread_ = std::thread([this] { run(); });
}

PeriodicThread::~PeriodicThread() {
  stop();
}

void PeriodicThread::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable())
    thread_.join();
}

void PeriodicThread::run() {
  auto next = std::chrono::steady_clock::now() + period_;
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    if (wake_.wait_until(lock, next, [this] { return stopping_; }))
      return;
    lock.unlock();
    work_();
    lock.lock();
    const auto now = std::chrono::steady_clock::now();
    next += period_;
    if (next <= now)  // overran: start counting again from now
      next = now + period_;
  }
}

}  // namespace minor
