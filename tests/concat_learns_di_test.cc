// Learning test: Concat on DI, within the budget of tests/di_learning.h but with the paper's
// 256-wide networks, goes beyond what any context-unaware memoryless policy (DR) can reach there.
// The paper's width because at 64 or 128 Concat found the goal under one actuator sign only within
// the budget; seed 0 alone because CI cannot fit a majority of seeds at 256.
// Measurements and the history of its budget: docs/learning_tests.md
#include "base/status_matchers.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "tests/di_learning.h"

namespace ctxrl::testing {
namespace {

TEST(ConcatLearnsDiTest, SolvesBothActuatorSignsWithinTheBudget) {
  ASSERT_OK_AND_ASSIGN(results::RunResult run, TrainOnDi("concat", "", PaperNetworks()));
  EXPECT_GT(Score(run, results::CONTEXT_SET_TRAIN), kBeyondAnyUnawarePolicy);
}

}  // namespace
}  // namespace ctxrl::testing
