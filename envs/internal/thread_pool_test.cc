#include "envs/internal/thread_pool.h"

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "gtest/gtest.h"

namespace ctxrl::envs::internal {
namespace {

TEST(ThreadPoolTest, CallsEveryIndexExactlyOnce) {
  for (int threads : {1, 2, 3}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.num_threads(), threads);
    for (int n : {0, 1, 2, 5, 20, 101}) {
      std::vector<std::atomic<int>> calls(static_cast<size_t>(n));
      pool.ParallelFor(n, [&](int i) { calls[static_cast<size_t>(i)].fetch_add(1); });
      for (int i = 0; i < n; ++i) EXPECT_EQ(calls[static_cast<size_t>(i)].load(), 1) << i;
    }
  }
}

TEST(ThreadPoolTest, UsesSeveralThreadsAndIsReusable) {
  ThreadPool pool(2);
  std::set<std::thread::id> ids;
  std::mutex mutex;
  for (int round = 0; round < 50; ++round) {
    pool.ParallelFor(4, [&](int) {
      std::lock_guard<std::mutex> lock(mutex);
      ids.insert(std::this_thread::get_id());
    });
  }
  EXPECT_EQ(ids.size(), 2u);  // chunk 1 always runs on the worker
}

TEST(ThreadPoolTest, ReturnsOnlyAfterAllWorkIsDone) {
  ThreadPool pool(3);
  std::atomic<int> done{0};
  pool.ParallelFor(9, [&](int) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    done.fetch_add(1);
  });
  EXPECT_EQ(done.load(), 9);
}

}  // namespace
}  // namespace ctxrl::envs::internal
