// Learning test: DMA*-SH on DI, with a context it infers from the transitions before each step and
// is never told, clearly beats DR at the same budget (tests/di_learning.h: the paper's 20 training
// contexts, 30 000 steps, seed 0).
//
// To fit CI, the shared hypernetwork is narrowed to z → 32 → 32 → the 4 360 weights of a 256 → 8 →
// 256 adapter (the paper's: 64, 64 and 16 672 weights of 256 → 32 → 256), which makes an update ~3×
// cheaper; the full-size method is run at the full budget (BENCHMARKS.md). Measured (seed 0; the
// same on any x86-64 CPU with AVX-512, docs/architecture.md): 78.8 / 79.0 / 74.0 (train / eval-in /
// eval-out; DR at this budget: 5.2 / 5.1 / 10.1, tests/dr_cannot_solve_di_test), 438 s with
// another learning test on the second core: beyond what any context-unaware memoryless policy can
// reach.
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
