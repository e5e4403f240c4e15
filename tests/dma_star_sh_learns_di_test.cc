// Learning test: DMA*-SH on DI, with a context it infers from the transitions before each step and
// is never told, clearly beats DR at the same budget (tests/di_learning.h: the paper's 20 training
// contexts, 30 000 steps), in most of seeds 0, 1, 2.
//
// To fit CI, the shared hypernetwork is narrowed to z → 32 → 32 → the 4 360 weights of a 256 → 8 →
// 256 adapter (the paper's: 64, 64 and 16 672 weights of 256 → 32 → 256), which makes an update ~3×
// cheaper; the full-size method is run at the full budget (BENCHMARKS.md). Measured (the same on
// any x86-64 CPU with AVX-512, docs/architecture.md; scores, train / eval-in / eval-out): seed 0
// 77.8 / 78.1 / 73.6, seed 1 75.7 / 75.8 / 70.3, so seed 2 is not trained; DR at this budget
// 0.0 / 0.0 / 0.7 (tests/dr_cannot_solve_di_test). 601 s for the two seeds with another learning
// test on the second core: beyond what any context-unaware memoryless policy can reach.
#include <vector>

#include "base/status_matchers.h"
#include "gtest/gtest.h"
#include "tests/di_learning.h"

namespace ctxrl::testing {
namespace {

TEST(DmaStarShLearnsDiTest, ClearlyBeatsDomainRandomisationAtTheSameBudget) {
  ASSERT_OK_AND_ASSIGN(
      std::vector<double> aers,
      TrainSeedsUntilMajority("dma_star_sh",
                              "adapter { bottleneck: 8 hypernetwork_hidden_sizes: [32, 32] }",
                              kLearningSeeds, kBeyondAnyUnawarePolicy));
  EXPECT_GT(CountAbove(aers, kBeyondAnyUnawarePolicy), kLearningSeeds / 2)
      << "training-set AER by seed: " << AersBySeed(aers);
}

}  // namespace
}  // namespace ctxrl::testing
