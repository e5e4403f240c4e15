// File: tensor/spin_team.h
//
// Helper threads for splitting one kernel (a GEMM) across the cores. ThreadPool's workers sleep
// on a condition variable between tasks, and waking one costs tens of microseconds — as much as
// a 240×256×256 product takes. A SpinTeam's helpers instead spin for a short while after each
// task, so that the next product of an update, typically microseconds away, starts at once;
// after `spin_microseconds` without work they sleep until the next Run.
//
//   SpinTeam team(2);
//   team.Run([&](int part) { ComputeRows(part * half, (part + 1) * half); });
#ifndef CTXRL_TENSOR_SPIN_TEAM_H_
#define CTXRL_TENSOR_SPIN_TEAM_H_

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace ctxrl::tensor {

class SpinTeam {
 public:
  // `num_threads` counts the calling thread: 1 runs everything inline. REQUIRES: >= 1.
  explicit SpinTeam(int num_threads, int64_t spin_microseconds = 200);
  ~SpinTeam();
  SpinTeam(const SpinTeam&) = delete;
  SpinTeam& operator=(const SpinTeam&) = delete;

  int num_threads() const { return static_cast<int>(helpers_.size()) + 1; }

  // Calls fn(part) for every part in [0, num_threads()): part 0 on the calling thread, the
  // others on the helpers; returns when all are done. One Run at a time (callers serialise).
  // `fn` is called through a pointer, never copied: a Run allocates nothing.
  template <typename Fn>
  void Run(const Fn& fn) {
    RunTask(&fn, [](const void* f, int part) { (*static_cast<const Fn*>(f))(part); });
  }

 private:
  void RunTask(const void* fn, void (*call)(const void*, int));
  void HelperLoop(int part);

  const int64_t spin_microseconds_;
  std::vector<std::thread> helpers_;
  const void* task_ = nullptr;                    // the Fn of the current Run
  void (*task_call_)(const void*, int) = nullptr;  // calls it for one part
  std::atomic<uint64_t> generation_{0};
  std::atomic<int> remaining_{0};
  std::atomic<bool> stop_{false};
  std::mutex mutex_;  // for sleeping helpers only
  std::condition_variable wake_;
};

}  // namespace ctxrl::tensor

#endif  // CTXRL_TENSOR_SPIN_TEAM_H_
