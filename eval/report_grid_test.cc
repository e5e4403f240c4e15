#include "eval/report_grid.h"

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"

namespace ctxrl::eval {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// A run evaluated once, at step 1000, on the paper's three sets: one context returning `aer`.
results::RunResult EvaluatedRun(const std::string& env, const std::string& method, int seed,
                                double aer) {
  results::RunResult run;
  run.set_env(env);
  run.set_method(method);
  run.set_seed(seed);
  results::Evaluation* evaluation = run.add_evaluations();
  evaluation->set_step(1000);
  for (results::ContextSet set :
       {results::CONTEXT_SET_TRAIN, results::CONTEXT_SET_EVAL_IN, results::CONTEXT_SET_EVAL_OUT}) {
    results::SetEvaluation* evaluated = evaluation->add_sets();
    evaluated->set_set(set);
    evaluated->add_contexts()->add_episode_returns(aer);
  }
  return run;
}

TEST(ReportGridTest, CellsAreEnvsOuterMethodsInnerWithRunsBySeed) {
  const std::vector<results::RunResult> runs = {
      EvaluatedRun("ode", "DMA*-SH", 1, 10), EvaluatedRun("di", "Zeta", 0, 20),
      EvaluatedRun("di", "DMA*-SH", 2, 30), EvaluatedRun("di", "DMA*-SH", 0, 40),
      EvaluatedRun("di", "DR", 5, 50)};
  ASSERT_OK_AND_ASSIGN(const RunGrid grid, ScoreRuns(runs));
  EXPECT_THAT(grid.envs, ElementsAre("di", "ode"));
  EXPECT_THAT(grid.methods, ElementsAre("DR", "DMA*-SH", "Zeta"));
  std::vector<std::string> cells;
  for (const Cell& cell : Cells(grid)) {
    std::string seeds;
    for (const ScoredRun& run : cell.runs) seeds += std::to_string(run.seed);
    cells.push_back(cell.env + "/" + cell.method + "/" + seeds);
  }
  EXPECT_THAT(cells, ElementsAre("di/DR/5", "di/DMA*-SH/02", "di/Zeta/0", "ode/DMA*-SH/1"));
  EXPECT_EQ(grid.Find("ode", "DR"), nullptr);
  ASSERT_NE(grid.Find("di", "DMA*-SH"), nullptr);
  EXPECT_EQ(grid.Find("di", "DMA*-SH")->front().score.at(results::CONTEXT_SET_TRAIN), 40.0);
}

TEST(ReportGridTest, RunWithoutASetIsAnErrorNamingIt) {
  std::vector<results::RunResult> runs = {EvaluatedRun("di", "DR", 0, 1),
                                          EvaluatedRun("di", "DR", 3, 1)};
  runs[1].mutable_evaluations(0)->mutable_sets()->RemoveLast();
  EXPECT_THAT(ScoreRuns(runs).status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("run (di, DR, seed 3) has no evaluation of set eval_out")));
}

TEST(ReportGridTest, UnknownEnvIsNotFound) {
  const std::vector<results::RunResult> runs = {EvaluatedRun("cartpol", "DR", 0, 1)};
  EXPECT_THAT(ScoreRuns(runs).status(),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("cartpol")));
}

}  // namespace
}  // namespace ctxrl::eval
