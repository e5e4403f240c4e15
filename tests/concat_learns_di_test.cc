// Learning test: Concat on DI, within the CI budget of tests/di_learning.h, goes beyond what any
// context-unaware memoryless policy (DR) can reach there, in most of seeds 0, 1, 2. Measured (the
// same on any x86-64 CPU with AVX-512, docs/architecture.md), training-set score: seed 0 77.6,
// seed 1 77.3 (eval-out 67.0, 67.9; DR at this budget: tests/dr_cannot_solve_di_test), 305 s for
// the two with another learning test on the second core.
#include <vector>

#include "base/status_matchers.h"
#include "gtest/gtest.h"
#include "tests/di_learning.h"

namespace ctxrl::testing {
namespace {

TEST(ConcatLearnsDiTest, SolvesBothActuatorSignsWithinTheBudget) {
  ASSERT_OK_AND_ASSIGN(
      std::vector<double> aers,
      TrainSeedsUntilMajority("concat", "", kLearningSeeds, kBeyondAnyUnawarePolicy));
  EXPECT_GT(CountAbove(aers, kBeyondAnyUnawarePolicy), kLearningSeeds / 2)
      << "training-set AER by seed: " << AersBySeed(aers);
}

}  // namespace
}  // namespace ctxrl::testing
