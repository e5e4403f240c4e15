// Learning test: DA (the Decision Adapter, with the explicit context) on DI, with the budget and
// CI-sized networks of tests/di_learning.h, goes beyond what any context-unaware memoryless policy
// (DR) can reach there, in most of seeds 0, 1, 2. Networks 64 wide because at the paper's 256 this
// DA needs twice the budget; its hypernetworks keep the paper's sizes (context → 64 → 64 → the
// 1 096 weights of a 64 → 8 → 64 adapter). The full-size method is run at the full budget
// (docs/benchmarks_log.md).
// Measurements and the history of its budget: docs/learning_tests.md
#include <vector>

#include "base/status_matchers.h"
#include "gtest/gtest.h"
#include "tests/di_learning.h"

namespace ctxrl::testing {
namespace {

TEST(DecisionAdapterLearnsDiTest, SolvesBothActuatorSignsWithinTheBudget) {
  ASSERT_OK_AND_ASSIGN(
      std::vector<double> aers,
      TrainSeedsUntilMajority("da", "", kLearningSeeds, kBeyondAnyUnawarePolicy));
  EXPECT_GT(CountAbove(aers, kBeyondAnyUnawarePolicy), kLearningSeeds / 2)
      << "training-set AER by seed: " << AersBySeed(aers);
}

}  // namespace
}  // namespace ctxrl::testing
