// File: envs/internal/thread_pool.h
//
// A small fixed-size thread pool for VectorEnv: ParallelFor(n, fn) runs fn(0..n-1) on the
// calling thread plus num_threads - 1 workers, each taking one contiguous chunk of indices,
// and returns when all calls have finished. Private to envs/ (tensor/ has its own pool; envs
// must not depend on it).
#ifndef CTXRL_ENVS_INTERNAL_THREAD_POOL_H_
#define CTXRL_ENVS_INTERNAL_THREAD_POOL_H_

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace ctxrl::envs::internal {

class ThreadPool {
 public:
  // REQUIRES: num_threads >= 1 (1 runs everything on the calling thread).
  explicit ThreadPool(int num_threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int num_threads() const { return static_cast<int>(workers_.size()) + 1; }

  // Calls fn(i) once for every i in [0, n); chunk t of the indices runs on thread t. fn must
  // be safe to call concurrently for different i. REQUIRES: not called concurrently with
  // itself (one owner drives the pool).
  void ParallelFor(int n, const std::function<void(int)>& fn);

 private:
  void WorkerLoop(int thread_index);
  void RunChunk(int thread_index, int n, const std::function<void(int)>& fn) const;

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable work_ready_;
  std::condition_variable work_done_;
  // guarded by mutex_
  const std::function<void(int)>* job_ = nullptr;
  int job_size_ = 0;
  uint64_t generation_ = 0;
  int busy_workers_ = 0;
  bool stopping_ = false;
};

}  // namespace ctxrl::envs::internal

#endif  // CTXRL_ENVS_INTERNAL_THREAD_POOL_H_
