// Learning test: DA (the Decision Adapter, with the explicit context) on DI, within the CI budget
// of tests/di_learning.h (the paper's 20 training contexts, 30 000 steps, seed 0), goes beyond
// what any context-unaware memoryless policy (DR) can reach there.
//
// To fit CI, each hypernetwork is narrowed to context → 32 → 32 → the 4 360 weights of a 256 → 8 →
// 256 adapter (the paper's: 64, 64 and 16 672 weights of 256 → 32 → 256); the full-size method is
// run at the full budget (BENCHMARKS.md). Measured (seed 0; the same on any x86-64 CPU with
// AVX-512, docs/architecture.md): 75.7 / 74.5 / 69.2 (train / eval-in / eval-out; DR at this
// budget: 5.2 / 5.1 / 10.1, tests/dr_cannot_solve_di_test), 197 s with another learning test on
// the second core. (One rounding change earlier, in Adam's square root, it scored 42.7: a single
// seed at this budget is that sensitive.)
#include <vector>

#include "base/status_matchers.h"
#include "gtest/gtest.h"
#include "tests/di_learning.h"

namespace ctxrl::testing {
namespace {

TEST(DecisionAdapterLearnsDiTest, SolvesBothActuatorSignsWithinTheBudget) {
  ASSERT_OK_AND_ASSIGN(
      std::vector<double> aers,
      TrainSeedsUntilMajority("da", "adapter { bottleneck: 8 hypernetwork_hidden_sizes: [32, 32] }",
                              kLearningSeeds, kBeyondAnyUnawarePolicy));
  EXPECT_GT(CountAbove(aers, kBeyondAnyUnawarePolicy), kLearningSeeds / 2)
      << "training-set AER by seed: " << AersBySeed(aers);
}

}  // namespace
}  // namespace ctxrl::testing
