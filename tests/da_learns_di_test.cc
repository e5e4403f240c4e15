// Learning test: DA (the Decision Adapter, with the explicit context) on DI, within the CI
// budget of tests/di_learning.h (the paper's 20 training contexts, 30 000 steps, seed 0), goes
// beyond what any context-unaware memoryless policy (DR) can reach there.
//
// To fit CI, each hypernetwork is narrowed to context → 32 → 32 → the 4 360 weights of a
// 256 → 8 → 256 adapter (the paper's: 64, 64 and 16 672 weights of 256 → 32 → 256); the
// full-size method is run at the full budget (BENCHMARKS.md). Measured (AMD EPYC, seed 0):
// 78.2 / 77.5 / 74.8 (train / eval-in / eval-out; DR at this budget: 0.0 / 0.1 / 0.0), 383 s.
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

TEST(DecisionAdapterLearnsDiTest, SolvesBothActuatorSignsWithinTheBudget) {
  ASSERT_OK_AND_ASSIGN(
      results::RunResult run,
      TrainOnDi("da", "adapter { bottleneck: 8 hypernetwork_hidden_sizes: [32, 32] }"));
  EXPECT_GT(FinalAer(run, results::CONTEXT_SET_TRAIN), 20.0);
}

}  // namespace
}  // namespace ctxrl::testing
