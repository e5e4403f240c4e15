#include "results/run_text.h"

#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"

namespace ctxrl::results {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// A set whose contexts have these episode returns.
void AddSet(Evaluation* evaluation, ContextSet kind,
            const std::vector<std::vector<double>>& returns) {
  SetEvaluation* set = evaluation->add_sets();
  set->set_set(kind);
  for (const std::vector<double>& episodes : returns) {
    ContextReturns* context = set->add_contexts();
    context->set_context_index(set->contexts_size() - 1);
    for (double r : episodes) context->add_episode_returns(r);
  }
}

// Two evaluations. Train's context means are 2 and 4 at step 0 (AER 3, not the episodes' mean
// 8/3) and 15 and 30 at step 5000 (AER 22.5); eval_in is compacted (mean 7 over 3 episodes)
// and held at 5000 only, eval_out at 0 only.
RunResult TwoEvaluations() {
  RunResult run;
  run.set_env("di");
  run.set_method("DMA*-SH");
  run.set_seed(3);
  run.set_config_text("sac {\n  total_steps: 5000\n}\n");
  run.set_wall_time_seconds(90);
  run.set_ctxrl_commit("abc123");
  run.set_complete(true);
  Evaluation* first = run.add_evaluations();
  first->set_step(0);
  AddSet(first, CONTEXT_SET_TRAIN, {{1, 3}, {4}});
  AddSet(first, CONTEXT_SET_EVAL_OUT, {{-4}});
  Evaluation* second = run.add_evaluations();
  second->set_step(5000);
  AddSet(second, CONTEXT_SET_TRAIN, {{10, 20}, {30}});
  ContextReturns* compacted = second->add_sets()->add_contexts();
  second->mutable_sets(1)->set_set(CONTEXT_SET_EVAL_IN);
  compacted->set_mean_return(7);
  compacted->set_num_episodes(3);
  return run;
}

TEST(RunResultTextTest, HeaderNamesTheRun) {
  const std::string text = RunResultText(TwoEvaluations());
  EXPECT_THAT(text, HasSubstr("env         di\n"));
  EXPECT_THAT(text, HasSubstr("method      DMA*-SH\n"));
  EXPECT_THAT(text, HasSubstr("seed        3\n"));
  EXPECT_THAT(text, HasSubstr("complete    yes\n"));
  EXPECT_THAT(text, HasSubstr("commit      abc123\n"));
  EXPECT_THAT(text, HasSubstr("wall time   90.0 s\n"));
  EXPECT_THAT(text, HasSubstr("2 evaluations (steps 0 to 5000)"));
  EXPECT_THAT(text, Not(HasSubstr("provenance")));
}

TEST(RunResultTextTest, ConfigIsIndented) {
  EXPECT_THAT(RunResultText(TwoEvaluations()),
              HasSubstr("config\n  sac {\n    total_steps: 5000\n  }\n"));
}

TEST(RunResultTextTest, AerPerSetPerStepAndScore) {
  const std::string text = RunResultText(TwoEvaluations());
  // columns in paper order; a set an evaluation lacks is a dash
  EXPECT_THAT(text, HasSubstr("      step      train    eval_in   eval_out\n"
                              "         0       3.00          -      -4.00\n"
                              "      5000      22.50       7.00          -\n"
                              "     score      22.50       7.00      -4.00\n"));
}

TEST(RunResultTextTest, UnscorableSetPrintsADash) {
  RunResult run = TwoEvaluations();
  run.mutable_evaluations(1)->mutable_sets(0)->mutable_contexts(1)->clear_episode_returns();
  run.mutable_evaluations(0)->mutable_sets(1)->clear_contexts();
  const std::string text = RunResultText(run);
  EXPECT_THAT(text, HasSubstr("         0       3.00          -          -\n"
                              "      5000          -       7.00          -\n"
                              "     score       3.00       7.00          -\n"));
}

TEST(RunResultTextTest, PartialRunAndProvenanceAreShown) {
  RunResult run = TwoEvaluations();
  run.set_complete(false);
  Provenance* provenance = run.mutable_provenance();
  provenance->set_commit("def456");
  provenance->set_dirty(true);
  provenance->set_variant("default");
  provenance->set_segments(2);
  provenance->set_wall_seconds(5400);
  provenance->set_cpu_seconds(9000);
  provenance->set_command("train --env=di");
  const std::string text = RunResultText(run);
  EXPECT_THAT(text, HasSubstr("complete    no: a partial result"));
  EXPECT_THAT(text,
              HasSubstr("provenance  commit def456 (uncommitted changes); variant default\n"));
  EXPECT_THAT(text, HasSubstr("2 segment(s), wall 90.0 min, cpu 2.50 h"));
  EXPECT_THAT(text, HasSubstr("command: train --env=di\n"));
}

TEST(RunResultTextTest, EmptyRunPrints) {
  const std::string text = RunResultText(RunResult());
  EXPECT_THAT(text, HasSubstr("config\n  (not recorded)\n"));
  EXPECT_THAT(text, HasSubstr("(no evaluations)"));
}

}  // namespace
}  // namespace ctxrl::results
