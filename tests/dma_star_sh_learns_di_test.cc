// Learning test: DMA*-SH on DI, with a context it infers from the transitions before each step and
// is never told, clearly beats DR at the same budget (tests/di_learning.h: the paper's 20 training
// contexts, 30 000 steps).
//
// Networks 128 wide (Table 3: 256; the other DI tests: 64), the adapter 128 → 16 → 128 (the
// paper's ratio), whose 4 240 weights the shared hypernetwork of the paper's size (z → 64 → 64)
// generates; the full-size method is run at the full budget (docs/benchmarks_log.md). Why 128: at
// 64 the policy had found the goal under one actuator sign only (AER 43.7 at 50 000 steps, seed 0).
// Measured (the same on any x86-64 CPU with AVX-512, docs/architecture.md; scores, train /
// eval-in / eval-out): seed 0 75.9 / 76.5 / 71.0, both signs found by 20 000 steps (79.4); DR at
// this budget: tests/dr_cannot_solve_di_test. Why one seed: a seed costs ~15 minutes on a
// 2.6 GHz Intel Xeon with another run on the second core, and CI has to fit there.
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
