// Learning test: Concat on DI, within the CI budget of tests/di_learning.h, goes beyond what any
// context-unaware memoryless policy (DR) can reach there. Measured (seed 0; the same on any x86-64
// CPU with AVX-512, docs/architecture.md): 72.9 / 73.1 / 69.3 (train / eval-in / eval-out; DR at
// this budget: 5.2 / 5.1 / 10.1, tests/dr_cannot_solve_di_test), 114 s with another learning test
// on the second core.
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
