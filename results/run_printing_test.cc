#include "results/run_printing.h"

#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"

namespace ctxrl::results {
namespace {

// An evaluation at `step` of train (returns `train`) and eval_out (`eval_out`), one context
// each with one episode.
Evaluation MakeEvaluation(int64_t step, double train, double eval_out) {
  Evaluation evaluation;
  evaluation.set_step(step);
  SetEvaluation* a = evaluation.add_sets();
  a->set_set(CONTEXT_SET_TRAIN);
  a->add_contexts()->add_episode_returns(train);
  SetEvaluation* b = evaluation.add_sets();
  b->set_set(CONTEXT_SET_EVAL_OUT);
  b->add_contexts()->add_episode_returns(eval_out);
  return evaluation;
}

RunResult MakeRun() {
  RunResult run;
  run.set_env("di");
  run.set_method("DR");
  run.set_seed(5);
  return run;
}

TEST(ResultTableTest, OneRowPerEvaluationThenTheScoreOfTheLastTwo) {
  RunResult run = MakeRun();
  *run.add_evaluations() = MakeEvaluation(0, 1.0, 2.0);
  *run.add_evaluations() = MakeEvaluation(1000, 4.0, 3.0);
  *run.add_evaluations() = MakeEvaluation(2000, 3.5, 6.25);
  EXPECT_EQ(ResultTable(run),
            "di / DR / seed 5\n"
            "      step      train   eval_out\n"
            "         0       1.00       2.00\n"
            "      1000       4.00       3.00\n"
            "      2000       3.50       6.25\n"
            "     score       4.00       6.25\n");
}

TEST(ResultTableTest, ARunWithoutEvaluationsSaysSo) {
  EXPECT_EQ(ResultTable(MakeRun()), "di / DR / seed 5\n      step\n(no evaluations)\n");
}

TEST(EvaluationSummaryTest, GivesTheStepAndEachSetsAerToOneDecimal) {
  EXPECT_EQ(EvaluationSummary(MakeEvaluation(1000, 12.34, 0.06)), "@1000 train 12.3 eval_out 0.1");
}

TEST(EvaluationSummaryTest, AveragesOverTheContextsOfTheSet) {
  Evaluation evaluation;
  evaluation.set_step(7);
  SetEvaluation* set = evaluation.add_sets();
  set->set_set(CONTEXT_SET_EVAL_IN);
  ContextReturns* first = set->add_contexts();
  first->add_episode_returns(1.0);
  first->add_episode_returns(3.0);  // mean 2
  set->add_contexts()->add_episode_returns(4.0);
  EXPECT_EQ(EvaluationSummary(evaluation), "@7 eval_in 3.0");
}

}  // namespace
}  // namespace ctxrl::results
