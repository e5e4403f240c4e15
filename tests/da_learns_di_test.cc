// Learning test: DA (the Decision Adapter, with the explicit context) on DI, with the CI budget
// and CI-sized networks of tests/di_learning.h, goes beyond what any context-unaware memoryless
// policy (DR) can reach there, in most of seeds 0, 1, 2. Its hypernetworks keep the paper's
// sizes (context → 64 → 64 → the 1 096 weights of a 64 → 8 → 64 adapter); the full-size method
// is run at the full budget (docs/benchmarks_log.md). Measured (the same on any x86-64 CPU with
// AVX-512, docs/architecture.md; scores, train / eval-in / eval-out): seed 0 73.1 / 72.1 / 65.4,
// seed 1 71.1 / 70.9 / 64.8 (both signs found between 20 000 and 25 000 steps), so seed 2 is not
// trained; DR at this budget: tests/dr_cannot_solve_di_test. 226 s and 214 s for the two on an
// Intel Xeon (2.6 GHz) with a training run on the other core. With the paper's 256-wide
// networks this DA needed 60 000 steps: 981 s for two seeds on an AMD EPYC about 3.7 times as
// fast as that Xeon at these runs.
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
