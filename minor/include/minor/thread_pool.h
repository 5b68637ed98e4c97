// A fixed pool of worker threads for per-particle work.
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace minor {

class ThreadPool {
 public:
  /// threads <= 0 means one per hardware thread; 1 runs everything inline.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  /// Runs fn(i) for i in [0, n), spread over the pool and the calling thread;
  /// returns when all are done. Which thread runs which i does not matter to
  /// callers whose fn(i) touches only item i.
  void parallelFor(int n, const std::function<void(int)>& fn);

 private:
  void workerLoop();
  void runItems();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(int)>* job_ = nullptr;
  int job_size_ = 0;
  int next_item_ = 0;
  int busy_ = 0;
  unsigned generation_ = 0;
  bool stop_ = false;
};

}  // namespace minor
