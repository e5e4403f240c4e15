// Learning test: Concat on DI, within the CI budget of tests/di_learning.h, goes beyond what any
// context-unaware memoryless policy (DR) can reach there. Measured (seed 0; the same on any x86-64
// CPU with AVX-512, docs/architecture.md): 72.9 / 73.1 / 69.3 (train / eval-in / eval-out; DR at
// this budget: 5.2 / 5.1 / 10.1, tests/dr_cannot_solve_di_test), 114 s with another learning test
// on the second core.
#include "base/status_matchers.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "tests/di_learning.h"

namespace ctxrl::testing {
namespace {

TEST(ConcatLearnsDiTest, SolvesBothActuatorSignsWithinTheBudget) {
  ASSERT_OK_AND_ASSIGN(results::RunResult run, TrainOnDi("concat"));
  EXPECT_GT(FinalAer(run, results::CONTEXT_SET_TRAIN), kBeyondAnyUnawarePolicy);
}

}  // namespace
}  // namespace ctxrl::testing
