#include "tensor/spin_team.h"

#include <chrono>

#include "base/check.h"

namespace ctxrl::tensor {
namespace {

inline void CpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

}  // namespace

SpinTeam::SpinTeam(int num_threads, int64_t spin_microseconds)
    : spin_microseconds_(spin_microseconds) {
  CTXRL_CHECK_GE(num_threads, 1) << "SpinTeam needs at least the calling thread";
  for (int part = 1; part < num_threads; ++part) {
    helpers_.emplace_back([this, part] { HelperLoop(part); });
  }
}

SpinTeam::~SpinTeam() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_.store(true);
  }
  wake_.notify_all();
  for (std::thread& helper : helpers_) helper.join();
}

void SpinTeam::RunTask(const void* fn, void (*call)(const void*, int)) {
  if (helpers_.empty()) {
    call(fn, 0);
    return;
  }
  task_ = fn;
  task_call_ = call;
  remaining_.store(static_cast<int>(helpers_.size()), std::memory_order_relaxed);
  {
    std::lock_guard<std::mutex> lock(mutex_);  // a sleeping helper sees the new generation
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  call(fn, 0);
  while (remaining_.load(std::memory_order_acquire) != 0) CpuRelax();
}

void SpinTeam::HelperLoop(int part) {
  using Clock = std::chrono::steady_clock;
  uint64_t seen = 0;
  for (;;) {
    // spin for the next task, then sleep
    const Clock::time_point spin_until =
        Clock::now() + std::chrono::microseconds(spin_microseconds_);
    uint64_t generation = generation_.load(std::memory_order_acquire);
    for (int spins = 0; generation == seen && !stop_.load(std::memory_order_relaxed); ++spins) {
      CpuRelax();
      if ((spins & 63) == 63 && Clock::now() > spin_until) {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] {
          return generation_.load(std::memory_order_acquire) != seen || stop_.load();
        });
      }
      generation = generation_.load(std::memory_order_acquire);
    }
    if (stop_.load()) return;
    seen = generation;
    task_call_(task_, part);
    remaining_.fetch_sub(1, std::memory_order_release);
  }
}

}  // namespace ctxrl::tensor
