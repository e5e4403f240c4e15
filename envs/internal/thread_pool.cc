#include "envs/internal/thread_pool.h"

#include "base/check.h"

namespace ctxrl::envs::internal {

ThreadPool::ThreadPool(int num_threads) {
  CTXRL_CHECK_GE(num_threads, 1) << "ThreadPool size";
  workers_.reserve(static_cast<size_t>(num_threads - 1));
  for (int t = 1; t < num_threads; ++t) workers_.emplace_back([this, t] { WorkerLoop(t); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  work_ready_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

void ThreadPool::RunChunk(int thread_index, int n, const std::function<void(int)>& fn) const {
  const int threads = num_threads();
  const int begin = static_cast<int>(static_cast<int64_t>(n) * thread_index / threads);
  const int end = static_cast<int>(static_cast<int64_t>(n) * (thread_index + 1) / threads);
  for (int i = begin; i < end; ++i) fn(i);
}

void ThreadPool::ParallelFor(int n, const std::function<void(int)>& fn) {
  if (workers_.empty() || n <= 1) {
    for (int i = 0; i < n; ++i) fn(i);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    CTXRL_CHECK(job_ == nullptr) << "ThreadPool::ParallelFor is not reentrant";
    job_ = &fn;
    job_size_ = n;
    busy_workers_ = static_cast<int>(workers_.size());
    ++generation_;
  }
  work_ready_.notify_all();
  RunChunk(0, n, fn);
  std::unique_lock<std::mutex> lock(mutex_);
  work_done_.wait(lock, [this] { return busy_workers_ == 0; });
  job_ = nullptr;
}

void ThreadPool::WorkerLoop(int thread_index) {
  uint64_t seen_generation = 0;
  while (true) {
    const std::function<void(int)>* job;
    int n;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      work_ready_.wait(lock, [&] { return stopping_ || generation_ != seen_generation; });
      if (stopping_) return;
      seen_generation = generation_;
      job = job_;
      n = job_size_;
    }
    RunChunk(thread_index, n, *job);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--busy_workers_ == 0) work_done_.notify_one();
    }
  }
}

}  // namespace ctxrl::envs::internal
