// Learning test: DMA* on DI, within the CI budget of tests/di_learning.h, goes beyond what any
// context-unaware memoryless policy (DR) can reach there — with a context it infers from the
// transitions before each step and is never told. Measured (seed 0; the same on any x86-64 CPU with
// AVX-512, docs/architecture.md): 73.9 / 73.4 / 65.0 (train / eval-in / eval-out; DR at this
// budget: 5.2 / 5.1 / 10.1, tests/dr_cannot_solve_di_test), 234 s with another learning test on
// the second core.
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
