#include "minor/thread_pool.h"

namespace minor {

ThreadPool::ThreadPool(int threads) {
  if (threads <= 0)
    threads = static_cast<int>(std::thread::hardware_concurrency());
  if (threads <= 0)
    threads = 1;
  for (int i = 1; i < threads; ++i)
    workers_.emplace_back([this] { workerLoop(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& t : workers_)
    t.join();
}

void ThreadPool::runItems() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (job_ != nullptr && next_item_ < job_size_) {
    const int i = next_item_++;
    const auto* job = job_;
    ++busy_;
    lock.unlock();
    (*job)(i);
    lock.lock();
    --busy_;
  }
  if (busy_ == 0)
    done_.notify_all();
}

void ThreadPool::workerLoop() {
  unsigned seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_)
        return;
      seen = generation_;
    }
    runItems();
  }
}

void ThreadPool::parallelFor(int n, const std::function<void(int)>& fn) {
  if (n <= 0)
    return;
  if (workers_.empty() || n == 1) {
    for (int i = 0; i < n; ++i)
      fn(i);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &fn;
    job_size_ = n;
    next_item_ = 0;
    ++generation_;
  }
  wake_.notify_all();
  runItems();
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return next_item_ >= job_size_ && busy_ == 0; });
  job_ = nullptr;
}

}  // namespace minor
