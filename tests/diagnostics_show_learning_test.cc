// A short DMA* run on DI writes its training diagnostics as CSV, and they show it learning: the
// dynamics model's loss falls and the critics' loss stays finite. What a user reads first when a
// run does not learn (docs/experiments.md, "Training diagnostics").
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "base/file_io.h"
#include "base/status_matchers.h"
#include "gtest/gtest.h"
#include "tests/di_learning.h"

namespace ctxrl {
namespace {

// The values of column `name`, one per row.
std::vector<double> Column(const std::vector<std::vector<std::string>>& rows,
                           const std::string& name) {
  std::vector<double> values;
  for (size_t c = 0; c < rows[0].size(); ++c) {
    if (rows[0][c] != name) continue;
    for (size_t r = 1; r < rows.size(); ++r) {
      double v = 0;
      EXPECT_TRUE(absl::SimpleAtod(rows[r][c], &v)) << rows[r][c];
      values.push_back(v);
    }
  }
  return values;
}

double MeanOf(const std::vector<double>& v, size_t from, size_t to) {
  double sum = 0;
  for (size_t i = from; i < to; ++i) sum += v[i];
  return sum / static_cast<double>(to - from);
}

TEST(DiagnosticsShowLearningTest, TheDynamicsLossFallsInTheCsvOfAShortDmaStarRun) {
  testing::DiBudget budget;
  budget.learning_starts = 1000;
  budget.total_steps = 3000;
  budget.eval_every = 3000;
  budget.eval_episodes = 1;
  budget.diagnostics_every = 100;
  budget.diagnostics_path = std::string(std::getenv("TEST_TMPDIR")) + "/dma_star.csv";
  ASSERT_OK_AND_ASSIGN(results::RunResult run, testing::TrainOnDi("dma_star", "", budget));
  EXPECT_EQ(run.diagnostics().updates_size(), 30);

  ASSERT_OK_AND_ASSIGN(std::string text, ReadFile(budget.diagnostics_path));
  std::vector<std::vector<std::string>> rows;
  for (absl::string_view line : absl::StrSplit(text, '\n', absl::SkipEmpty())) {
    rows.push_back(absl::StrSplit(line, ','));
  }
  ASSERT_EQ(rows.size(), 31u) << text;
  const std::vector<double> dynamics = Column(rows, "method_loss");
  const std::vector<double> critic = Column(rows, "critic_loss");
  const std::vector<double> updates_per_second = Column(rows, "updates_per_second");
  ASSERT_EQ(dynamics.size(), 30u);
  ASSERT_EQ(critic.size(), 30u);
  std::printf("dynamics loss %.4g -> %.4g, critic loss %.4g -> %.4g, %.0f updates/s\n",
              dynamics.front(), dynamics.back(), critic.front(), critic.back(),
              updates_per_second.back());
  EXPECT_LT(MeanOf(dynamics, 27, 30), 0.5 * MeanOf(dynamics, 0, 3));
  for (double loss : critic) EXPECT_TRUE(std::isfinite(loss));
  EXPECT_GT(updates_per_second.back(), 0);
}

}  // namespace
}  // namespace ctxrl
