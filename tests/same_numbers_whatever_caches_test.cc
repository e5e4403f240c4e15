// A run must give the same bits on every x86-64 CPU with AVX-512 (docs/architecture.md,
// "Numerics"). Eigen blocks its products by the cache sizes the CPU reports; this trains the
// same short runs while Eigen is told the caches of different CPUs and expects identical
// RunResults. DMA* and DMA*-SH cover every kind of product of the library: SAC's GEMMs, the
// LSTM encoder's weight gradients (depth batch × window, beyond one blocking pass), the
// dynamics model's adapters (batched GEMV and outer products) and narrow heads.
#include <array>
#include <cstddef>
#include <string>

#include "Eigen/Core"
#include "base/file_io.h"
#include "base/status_matchers.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "tests/di_learning.h"

namespace ctxrl::testing {
namespace {

// L1, L2, L3 bytes: a Skylake-SP Xeon, and a small made-up CPU whose L1 halves Eigen's depth
// blocking (the Zen 5 EPYC and Sapphire Rapids Xeon L1s of 48 KiB give the same depth as
// 32 KiB at these shapes)
constexpr std::array<std::array<std::ptrdiff_t, 3>, 2> kCacheConfigs = {{
    {32 << 10, 1 << 20, 32 << 20},
    {16 << 10, 256 << 10, 4 << 20},
}};

// The run's result and its final agent (every weight, moment and stream), as bytes.
std::string RunUnder(const std::array<std::ptrdiff_t, 3>& caches, const std::string& method,
                     DiBudget budget) {
  Eigen::setCpuCacheSizes(caches[0], caches[1], caches[2]);
  budget.checkpoint_path = ::testing::TempDir() + "/" + method + ".checkpoint";
  absl::StatusOr<results::RunResult> run = TrainOnDi(method, "", budget);
  EXPECT_OK(run.status());
  if (!run.ok()) return "";
  run->clear_wall_time_seconds();
  absl::StatusOr<std::string> agent = ReadFile(budget.checkpoint_path);
  EXPECT_OK(agent.status());
  return run->SerializeAsString() + agent.value_or("");
}

void ExpectSameBitsUnderEveryCacheConfig(const std::string& method, const DiBudget& budget) {
  const std::string first = RunUnder(kCacheConfigs[0], method, budget);
  for (size_t i = 1; i < kCacheConfigs.size(); ++i) {
    EXPECT_TRUE(RunUnder(kCacheConfigs[i], method, budget) == first)
        << method << ": cache config " << i << " trains to other numbers than config 0";
  }
}

// a short run: `updates` updates after 1 000 random vector steps, one evaluation episode. The
// final agent's bytes show any difference in any product from the first update on.
DiBudget ShortRun(int updates) {
  DiBudget budget;
  budget.learning_starts = 1000;
  budget.total_steps = updates;
  budget.eval_episodes = 1;
  budget.network_width = 0;  // the paper's networks: products that span several cache blocks
  return budget;
}

TEST(SameNumbersWhateverCachesTest, DmaStar) {
  ExpectSameBitsUnderEveryCacheConfig("dma_star", ShortRun(500));
}

TEST(SameNumbersWhateverCachesTest, DmaStarSh) {
  ExpectSameBitsUnderEveryCacheConfig("dma_star_sh", ShortRun(100));
}

}  // namespace
}  // namespace ctxrl::testing
