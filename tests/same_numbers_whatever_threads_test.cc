// A run must give the same bits at any GEMM thread count (docs/architecture.md, "Two cores on
// one update"): two threads split the large products (each part starting where the whole
// product's register tiles do) and run the dynamics model's backward half beside SAC's RL
// steps. DMA*-SH has every kind of split: SAC's and the hypernetwork's GEMMs by rows and by
// columns, the consumers' batched GEMVs by entries, the LSTM encoder by batch rows, and the
// relay of an ended half's thread into the other's products.
#include <string>

#include "base/file_io.h"
#include "base/status_matchers.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "tests/di_learning.h"

namespace ctxrl::testing {
namespace {

TEST(SameNumbersWhateverThreadsTest, DmaStarShOnTwoThreadsTrainsAsOnOne) {
  std::string results[2];
  for (const int threads : {1, 2}) {
    DiBudget budget;
    budget.learning_starts = 1000;
    budget.total_steps = 100;  // updates
    budget.checkpoint_path = ::testing::TempDir() + "/threads" + std::to_string(threads);
    budget.eval_episodes = 1;
    budget.gemm_threads = threads;
    budget.network_width = 0;  // the paper's networks: products large enough to be split
    absl::StatusOr<results::RunResult> run = TrainOnDi("dma_star_sh", "", budget);
    ASSERT_OK(run.status());
    run->clear_wall_time_seconds();
    run->clear_config_text();  // which names the thread count
    // and the final agent (every weight, moment and stream): any difference in any product
    // shows from the first update on
    ASSERT_OK_AND_ASSIGN(const std::string agent, ReadFile(budget.checkpoint_path));
    results[threads - 1] = run->SerializeAsString() + agent;
  }
  EXPECT_TRUE(results[0] == results[1]) << "two GEMM threads train to other numbers than one";
}

}  // namespace
}  // namespace ctxrl::testing
