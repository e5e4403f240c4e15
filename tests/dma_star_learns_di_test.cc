// Learning test: DMA* on DI, within the budget and CI-sized networks of tests/di_learning.h,
// goes beyond what any context-unaware memoryless policy (DR) can reach there — with a context it
// infers from the transitions before each step and is never told — in most of seeds 0, 1, 2. The
// context encoder keeps the paper's sizes.
// Measurements and the history of its budget: docs/learning_tests.md
#include <vector>

#include "base/status_matchers.h"
#include "gtest/gtest.h"
#include "tests/di_learning.h"

namespace ctxrl::testing {
namespace {

TEST(DmaStarLearnsDiTest, InfersTheActuatorSignWithinTheBudget) {
  ASSERT_OK_AND_ASSIGN(
      std::vector<double> aers,
      TrainSeedsUntilMajority("dma_star", "", kLearningSeeds, kBeyondAnyUnawarePolicy));
  EXPECT_GT(CountAbove(aers, kBeyondAnyUnawarePolicy), kLearningSeeds / 2)
      << "training-set AER by seed: " << AersBySeed(aers);
}

}  // namespace
}  // namespace ctxrl::testing
