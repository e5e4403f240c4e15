// Learning test: DMA* on DI, within the CI budget and CI-sized networks of tests/di_learning.h,
// goes beyond what any context-unaware memoryless policy (DR) can reach there — with a context it
// infers from the transitions before each step and is never told — in most of seeds 0, 1, 2. The
// context encoder keeps the paper's sizes. Measured (the same on any x86-64 CPU with AVX-512,
// docs/architecture.md; scores, train / eval-in / eval-out): seed 0 76.4 / 76.5 / 70.3, seed 1
// 77.6 / 76.7 / 67.8 (both signs found by 25 000 and 30 000 steps), so seed 2 is not trained; DR
// at this budget: tests/dr_cannot_solve_di_test. 154 s and 161 s for the two on an Intel Xeon
// (2.6 GHz) with a training run on the other core.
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
