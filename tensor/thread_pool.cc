#include "tensor/thread_pool.h"

#include <algorithm>

#include "base/check.h"

namespace ctxrl::tensor {
namespace {

// range `part` of `parts` equal splits of [0, n)
std::pair<int64_t, int64_t> Range(int64_t n, int parts, int part) {
  const int64_t begin = n * part / parts, end = n * (part + 1) / parts;
  return {begin, end};
}

}  // namespace

ThreadPool::ThreadPool(int num_threads) {
  CTXRL_CHECK_GE(num_threads, 1) << "ThreadPool size";
  for (int i = 1; i < num_threads; ++i) workers_.emplace_back([this, i] { WorkerLoop(i); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  work_ready_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::ParallelFor(int64_t n, const std::function<void(int64_t, int64_t)>& fn) {
  const int parts = num_threads();
  if (parts == 1 || n <= 1) {
    if (n > 0) fn(0, n);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    task_ = &fn;
    task_size_ = n;
    pending_ = parts - 1;
    ++generation_;
  }
  work_ready_.notify_all();
  const auto [begin, end] = Range(n, parts, 0);
  if (begin < end) fn(begin, end);
  std::unique_lock<std::mutex> lock(mutex_);
  work_done_.wait(lock, [this] { return pending_ == 0; });
  task_ = nullptr;
}

void ThreadPool::WorkerLoop(int index) {
  uint64_t seen = 0;
  while (true) {
    const std::function<void(int64_t, int64_t)>* task;
    int64_t n;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      work_ready_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      task = task_;
      n = task_size_;
    }
    const auto [begin, end] = Range(n, num_threads(), index);
    if (begin < end) (*task)(begin, end);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--pending_ == 0) work_done_.notify_one();
    }
  }
}

}  // namespace ctxrl::tensor
