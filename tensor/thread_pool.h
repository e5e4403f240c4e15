// File: tensor/thread_pool.h
//
// A fixed pool of worker threads for coarse parallelism: across the batch, across the twin
// critics, across the 20 environments. Work is split into one contiguous range per thread,
// never finer, because on two cores a thread hand-off costs more than a small kernel.
#ifndef CTXRL_TENSOR_THREAD_POOL_H_
#define CTXRL_TENSOR_THREAD_POOL_H_

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace ctxrl::tensor {

class ThreadPool {
 public:
  // `num_threads` counts the calling thread: 1 runs everything inline.
  // REQUIRES: num_threads >= 1.
  explicit ThreadPool(int num_threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int num_threads() const { return static_cast<int>(workers_.size()) + 1; }

  // Calls fn(begin, end) on disjoint ranges covering [0, n), one per thread, and returns when
  // all are done. The caller's thread takes the first range. Not reentrant.
  void ParallelFor(int64_t n, const std::function<void(int64_t, int64_t)>& fn);

 private:
  void WorkerLoop(int index);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable work_ready_, work_done_;
  const std::function<void(int64_t, int64_t)>* task_ = nullptr;
  int64_t task_size_ = 0;
  uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
};

}  // namespace ctxrl::tensor

#endif  // CTXRL_TENSOR_THREAD_POOL_H_
