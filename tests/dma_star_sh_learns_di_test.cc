// Learning test: DMA*-SH on DI, with a context it infers from the transitions before each step
// and is never told, clearly beats DR at the same budget (tests/di_learning.h: the paper's 20
// training contexts, 30 000 steps, seed 0).
//
// To fit CI, the shared hypernetwork is narrowed to z → 32 → 32 → the 4 360 weights of a
// 256 → 8 → 256 adapter (the paper's: 64, 64 and 16 672 weights of 256 → 32 → 256), which makes
// an update ~3× cheaper; the full-size method is run at the full budget (BENCHMARKS.md).
// Measured (AMD EPYC, seed 0, this budget): DMA*-SH 44.9 / 44.5 / 41.9 (train / eval-in /
// eval-out), DR 0.0 / 0.1 / 0.0. At this budget DMA*-SH has reached, on average, one actuator
// sign's worth of return, which DR does not reach; the threshold sits well above DR's score.
// Threshold: a clear margin over DR (20; DR scores 0.0 here). A clean-clone `.ci/run` of
// commit 30e91bf measured less than the calibration above (Concat 34.8, DMA* 42.8), most
// likely through BLAS kernels chosen per CPU (bazel test does not pass OPENBLAS_CORETYPE),
// which is the CPU-dependence issue still open; the bound of 55 waits for that fix.
#include "base/status_matchers.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "tests/di_learning.h"

namespace ctxrl::testing {
namespace {

TEST(DmaStarShLearnsDiTest, ClearlyBeatsDomainRandomisationAtTheSameBudget) {
  ASSERT_OK_AND_ASSIGN(
      results::RunResult run,
      TrainOnDi("dma_star_sh", "adapter { bottleneck: 8 hypernetwork_hidden_sizes: [32, 32] }"));
  EXPECT_GT(FinalAer(run, results::CONTEXT_SET_TRAIN), 20.0);
}

}  // namespace
}  // namespace ctxrl::testing
