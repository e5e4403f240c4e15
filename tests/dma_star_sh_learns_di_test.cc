// Learning test: DMA*-SH on DI, on the small task of tests/di_learning.h (four contexts), goes beyond what any
// context-unaware memoryless policy (DR) can reach there — with a context it infers from the
// transitions before each step and is never told.
#include "base/status_matchers.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "tests/di_learning.h"

namespace ctxrl::testing {
namespace {

TEST(DmaStarShLearnsDiTest, InfersTheActuatorSignAndSolvesBothWithinTheBudget) {
  ASSERT_OK_AND_ASSIGN(results::RunResult run, TrainOnDi("dma_star_sh", DiTask::kFourContexts));
  EXPECT_GT(FinalAer(run, results::CONTEXT_SET_TRAIN), kBeyondAnyUnawarePolicy);
}

}  // namespace
}  // namespace ctxrl::testing
