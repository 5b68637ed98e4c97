// The worker pool: every item runs once, in place, on as many threads as asked.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "minor/thread_pool.h"

using minor::ThreadPool;

TEST(ThreadPool, SizeCountsTheCallingThread) {
  EXPECT_EQ(ThreadPool(1).size(), 1);
  EXPECT_EQ(ThreadPool(3).size(), 3);
  EXPECT_GE(ThreadPool(0).size(), 1);  // one per hardware thread
  EXPECT_GE(ThreadPool(-2).size(), 1);
}

// Every item runs exactly once, and what it writes lands in its own place.
TEST(ThreadPool, EveryItemRunsOnceAndItsResultLandsInPlace) {
  ThreadPool pool(4);
  const int n = 5000;
  std::vector<std::atomic<int>> runs(n);
  std::vector<long> out(n, -1);
  pool.parallelFor(n, [&](int i) {
    runs[static_cast<size_t>(i)].fetch_add(1);
    out[static_cast<size_t>(i)] = static_cast<long>(i) * i;
  });
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(runs[static_cast<size_t>(i)].load(), 1) << i;
    EXPECT_EQ(out[static_cast<size_t>(i)], static_cast<long>(i) * i) << i;
  }
}

// parallelFor returns only when every item is done, even items that take long.
TEST(ThreadPool, ReturnsOnlyWhenEveryItemIsDone) {
  ThreadPool pool(3);
  std::vector<int> done(12, 0);
  pool.parallelFor(12, [&](int i) {
    if (i % 4 == 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    done[static_cast<size_t>(i)] = 1;
  });
  for (size_t i = 0; i < done.size(); ++i)
    EXPECT_EQ(done[i], 1) << i;
}

// One thread runs everything on the caller, in order; so does a single item.
TEST(ThreadPool, OneThreadRunsInlineInOrder) {
  ThreadPool pool(1);
  std::vector<int> order;
  std::set<std::thread::id> threads;
  pool.parallelFor(50, [&](int i) {
    order.push_back(i);
    threads.insert(std::this_thread::get_id());
  });
  ASSERT_EQ(order.size(), 50u);
  for (int i = 0; i < 50; ++i)
    EXPECT_EQ(order[static_cast<size_t>(i)], i);
  EXPECT_EQ(threads, std::set<std::thread::id>{std::this_thread::get_id()});
  ThreadPool four(4);
  std::thread::id ran;
  four.parallelFor(1, [&](int) { ran = std::this_thread::get_id(); });
  EXPECT_EQ(ran, std::this_thread::get_id());
}

// No threads beyond the pool's run its items.
TEST(ThreadPool, ItemsRunOnThePoolsThreadsOnly) {
  ThreadPool pool(3);
  std::mutex m;
  std::set<std::thread::id> threads;
  pool.parallelFor(3000, [&](int) {
    std::lock_guard<std::mutex> lock(m);
    threads.insert(std::this_thread::get_id());
  });
  EXPECT_GE(threads.size(), 1u);
  EXPECT_LE(threads.size(), 3u);
}

// A pool serves job after job (of any size, none at all too), and shuts down
// cleanly whether it ever ran one or not.
TEST(ThreadPool, ServesManyJobsAndShutsDownCleanly) {
  for (int k = 0; k < 20; ++k) {
    ThreadPool idle(3);  // its workers joined at once
  }
  ThreadPool pool(3);
  for (int job = 0; job < 300; ++job) {
    const int n = job % 7;
    std::atomic<long> sum{0};
    pool.parallelFor(n, [&](int i) { sum += i + 1; });
    EXPECT_EQ(sum.load(), static_cast<long>(n) * (n + 1) / 2) << "job " << job;
  }
}
