#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include <ros/callback_queue.h>
#include <boost/make_shared.hpp>

#include "queue_thread.h"

namespace minor {
namespace {

class Record : public ros::CallbackInterface {
 public:
  Record(std::vector<int>* out, int id, std::atomic<int>* done) : out_(out), id_(id), done_(done) {}
  CallResult call() override {
    out_->push_back(id_);  // only the queue's thread writes
    ++*done_;
    return Success;
  }

 private:
  std::vector<int>* out_;
  int id_;
  std::atomic<int>* done_;
};

// Waits (at most 10 s) for a condition another thread makes true.
template <typename Condition>
bool eventually(Condition condition) {
  for (int i = 0; i < 1000 && !condition(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return condition();
}

TEST(QueueThread, CallsEveryQueuedCallbackInOrder) {
  ros::CallbackQueue queue;
  std::vector<int> calls;
  std::atomic<int> done{0};
  QueueThread thread(&queue, 5.0);  // a long idle wake: callbacks must not wait for it
  for (int i = 0; i < 20; ++i)
    queue.addCallback(boost::make_shared<Record>(&calls, i, &done));
  ASSERT_TRUE(eventually([&] { return done.load() == 20; }));
  thread.stop();
  std::vector<int> expected;
  for (int i = 0; i < 20; ++i)
    expected.push_back(i);
  EXPECT_EQ(calls, expected);
}

TEST(QueueThread, StopEndsTheThreadAndLeavesLaterCallbacksQueued) {
  ros::CallbackQueue queue;
  std::vector<int> calls;
  std::atomic<int> done{0};
  QueueThread thread(&queue, 5.0);
  thread.stop();  // returns although the thread was waiting for 5 s
  thread.stop();  // twice is harmless
  queue.addCallback(boost::make_shared<Record>(&calls, 1, &done));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(done.load(), 0);
  EXPECT_FALSE(queue.empty());
}

TEST(PeriodicThread, CallsAtItsPeriodUntilStopped) {
  std::atomic<int> calls{0};
  PeriodicThread thread(0.01, [&] { ++calls; });
  ASSERT_TRUE(eventually([&] { return calls.load() >= 5; }));
  thread.stop();
  const int at_stop = calls.load();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(calls.load(), at_stop);  // never called after stop() returned
}

TEST(PeriodicThread, FirstCallComesOnePeriodLater) {
  std::atomic<int> calls{0};
  PeriodicThread thread(30.0, [&] { ++calls; });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  thread.stop();  // returns at once, not after the 30 s period
  EXPECT_EQ(calls.load(), 0);
}

}  // namespace
}  // namespace minor
