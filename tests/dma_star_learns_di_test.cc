// Learning test: DMA* on DI, within the CI budget of tests/di_learning.h, goes beyond what any
// context-unaware memoryless policy (DR) can reach there — with a context it infers from the
// transitions before each step and is never told — in most of seeds 0, 1, 2. Measured (the same on
// any x86-64 CPU with AVX-512, docs/architecture.md; scores, train / eval-in / eval-out): seed 0
// 76.2 / 76.0 / 72.3 (its 25 000-step evaluation; 47.6 at 30 000), seed 1 34.2 / 32.3 / 21.2 (one
// actuator sign so far), seed 2 75.6 / 75.6 / 74.1; DR at this budget 0.0 / 0.0 / 0.7
// (tests/dr_cannot_solve_di_test). 605 s for the three seeds with another learning test on the
// second core.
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
