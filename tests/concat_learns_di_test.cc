// Learning test: Concat on DI, within the CI budget of tests/di_learning.h but with the paper's
// 256-wide networks, goes beyond what any context-unaware memoryless policy (DR) can reach there.
// Measured (the same on any x86-64 CPU with AVX-512, docs/architecture.md), training-set score:
// seed 0 77.6, seed 1 77.3 (eval-out 67.0, 67.9; DR at this budget: tests/dr_cannot_solve_di_test).
// Why the paper's width: with the CI-sized 64-wide networks Concat had found the goal under one
// actuator sign only (AER 35.5 and 35.1 for seeds 0 and 1 at 50 000 steps; 44.3 for seed 0 with
// 128-wide ones at 30 000), where DA and DMA* at 64 found both by 30 000. Why one seed: a
// 256-wide seed took 353 s in CI on a 2.6 GHz Intel Xeon, and CI has to fit there; the majority
// of seeds 0, 1, 2 that the cheaper tests ask for (di_learning.h) would double that.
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
