// Learning test: DA (the Decision Adapter, with the explicit context) on DI, with the CI budget of
// tests/di_learning.h but 60 000 steps, goes beyond what any context-unaware memoryless policy
// (DR) can reach there, in most of seeds 0, 1, 2.
//
// To fit CI, each hypernetwork is narrowed to context → 32 → 32 → the 4 360 weights of a 256 → 8 →
// 256 adapter (the paper's: 64, 64 and 16 672 weights of 256 → 32 → 256); the full-size method is
// run at the full budget (BENCHMARKS.md). Why 60 000 steps: this DA finds the goal under one
// actuator sign by 15 000–20 000 steps, but the other sign only later, and how much later varies
// (training-set AER, evaluated every 5 000 steps: seed 0 stays at ~44 until 50 000 and reaches
// 73.7 at 55 000; seed 1 ~37 until 45 000, then 76.7 at 50 000; seed 2 77.0 at 25 000). At
// 30 000 steps only seed 2 had learned. Scores at 60 000 steps: seed 0 77.3, seed 1 78.2 (so seed
// 2 is not trained), 981 s for the two with another learning test on the second core.
#include <vector>

#include "base/status_matchers.h"
#include "gtest/gtest.h"
#include "tests/di_learning.h"

namespace ctxrl::testing {
namespace {

TEST(DecisionAdapterLearnsDiTest, SolvesBothActuatorSignsWithinTheBudget) {
  DiBudget budget;
  budget.total_steps = 60000;
  ASSERT_OK_AND_ASSIGN(
      std::vector<double> aers,
      TrainSeedsUntilMajority("da", "adapter { bottleneck: 8 hypernetwork_hidden_sizes: [32, 32] }",
                              kLearningSeeds, kBeyondAnyUnawarePolicy, budget));
  EXPECT_GT(CountAbove(aers, kBeyondAnyUnawarePolicy), kLearningSeeds / 2)
      << "training-set AER by seed: " << AersBySeed(aers);
}

}  // namespace
}  // namespace ctxrl::testing
