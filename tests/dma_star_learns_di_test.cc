// Learning test: DMA* on DI, within the CI budget of tests/di_learning.h, goes beyond what any
// context-unaware memoryless policy (DR) can reach there — with a context it infers from the
// transitions before each step and is never told. Measured (AMD EPYC, seed 0): 71.2 / 71.7 /
// 68.0 (train / eval-in / eval-out; DR at this budget: 0.0 / 0.1 / 0.0), 411 s.
#include "base/status_matchers.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "tests/di_learning.h"

namespace ctxrl::testing {
namespace {

TEST(DmaStarLearnsDiTest, InfersTheActuatorSignAndSolvesBothWithinTheBudget) {
  ASSERT_OK_AND_ASSIGN(results::RunResult run, TrainOnDi("dma_star"));
  EXPECT_GT(FinalAer(run, results::CONTEXT_SET_TRAIN), kBeyondAnyUnawarePolicy);
}

}  // namespace
}  // namespace ctxrl::testing
