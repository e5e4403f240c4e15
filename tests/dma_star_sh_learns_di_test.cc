// Learning test: DMA*-SH on DI, with a context it infers from the transitions before each step and
// is never told, goes beyond what any context-unaware memoryless policy (DR) can reach at the
// budget of tests/di_learning.h, seed 0 alone (CI cannot fit a majority of seeds at this width).
// Networks 128 wide (Table 3: 256; the other DI tests: 64), since at 64 it found the goal under one
// actuator sign only; the adapter 128 → 16 → 128 (the paper's ratio), whose 4 240 weights the
// shared hypernetwork of the paper's size (z → 64 → 64) generates. The full-size method is run at
// the full budget (docs/benchmarks_log.md).
// Measurements and the history of its budget: docs/learning_tests.md
#include "base/status_matchers.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "tests/di_learning.h"

namespace ctxrl::testing {
namespace {

TEST(DmaStarShLearnsDiTest, ClearlyBeatsDomainRandomisationAtTheSameBudget) {
  DiBudget budget;
  budget.network_width = 128;
  ASSERT_OK_AND_ASSIGN(results::RunResult run, TrainOnDi("dma_star_sh", "", budget));
  EXPECT_GT(Score(run, results::CONTEXT_SET_TRAIN), kBeyondAnyUnawarePolicy);
}

}  // namespace
}  // namespace ctxrl::testing
