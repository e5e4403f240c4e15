#include "eval/reproduction/reproduction_report.h"

#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "base/status_matchers.h"
#include "eval/reproduction/ledger.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "results/scoring.h"

namespace ctxrl::eval::reproduction {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::HasSubstr;
using ::testing::Not;

// A run whose every set scores `final_aer` at its last evaluation and `first_aer` before.
results::RunResult MakeRun(const std::string& env, const std::string& method, int64_t seed,
                       double first_aer, double final_aer, double cpu_seconds = 600.0) {
  results::RunResult run;
  run.set_env(env);
  run.set_method(method);
  run.set_seed(seed);
  run.set_complete(true);
  run.set_config_text("sac {\n  total_steps: 100\n}\n");
  for (int step : {0, 50, 100}) {
    results::Evaluation* evaluation = run.add_evaluations();
    evaluation->set_step(step);
    for (results::ContextSet set : results::PaperContextSets()) {
      results::SetEvaluation* s = evaluation->add_sets();
      s->set_set(set);
      results::ContextReturns* context = s->add_contexts();
      context->set_mean_return(step == 100 ? final_aer : first_aer);
      context->set_num_episodes(10);
    }
  }
  results::Provenance* provenance = run.mutable_provenance();
  provenance->set_commit("c0ffee");
  provenance->set_cpu("AMD EPYC");
  provenance->set_cpu_seconds(cpu_seconds);
  provenance->set_wall_seconds(cpu_seconds + 10);
  provenance->set_variant(SplitMethodLabel(method).variant);
  return run;
}

ReproductionInputs Inputs() {
  ReproductionInputs inputs;
  inputs.command = "report";
  inputs.ledger_path = "ledger/";
  PaperCell* cell = inputs.paper.add_cells();
  cell->set_env("di");
  cell->set_method("DR");
  cell->set_aer(22);
  cell = inputs.paper.add_cells();
  cell->set_env("di");
  cell->set_method("DMA*-SH");
  cell->set_aer(76);
  GridStage* stage = inputs.grid.add_stage();
  stage->set_name("1");
  stage->set_description("DI");
  stage->add_envs("di");
  stage->add_methods("DR");
  stage->add_methods("DMA*-SH");
  for (int seed = 0; seed < 3; ++seed) stage->add_seeds(seed);
  return inputs;
}

ReproductionOptions FastOptions() {
  ReproductionOptions options;
  options.bootstrap.reps = 200;
  return options;
}

TEST(ReproductionReportTest, CellsStandBesideThePapersWithTheirCiAndTheGridsProgress) {
  ReproductionInputs inputs = Inputs();
  for (int seed = 0; seed < 3; ++seed) {
    inputs.runs.push_back(MakeRun("di", "DR", seed, 10.0, 22.0));         // the paper's value
    inputs.runs.push_back(MakeRun("di", "DMA*-SH", seed, 90.0, 40.0 + seed));  // max of last two
  }
  inputs.oracle = {{"di", "train", 80, "bang-bang"}, {"di", "eval_in", 80, "bang-bang"},
                   {"di", "eval_out", 71, "bang-bang"}};
  ASSERT_OK_AND_ASSIGN(ReproductionFiles files, BuildReproductionReport(inputs, FastOptions()));
  const std::string& md = files.markdown;
  // seeds agree exactly: the CI is the point, and it holds the paper's 22
  EXPECT_THAT(md, HasSubstr("| di | DR | 0, 1, 2 | 22.0 [22.0, 22.0] | 22 | +0.0 | yes |"));
  // max of the last two evaluations: 90 at step 50 beats the final 40-42
  EXPECT_THAT(md, HasSubstr("| di | DMA*-SH | 0, 1, 2 | 90.0 [90.0, 90.0] | 76 | +14.0 | no |"));
  EXPECT_THAT(md, HasSubstr("1 hold the paper's value inside our CI and 1 do not (di / DMA*-SH)"));
  EXPECT_THAT(md, HasSubstr("| di | DMA*-SH | 3 | 90.0 | 41.0 | +49.0 |"));  // the rule's effect
  EXPECT_THAT(md, HasSubstr("| di | *oracle (told the context)* | – | 77.0 |"));
  EXPECT_THAT(md, HasSubstr("| 1 | DI | 2 / 2 | 6 / 6 |"));
  // P(DMA*-SH > DR) = 1 on every set
  EXPECT_THAT(md, HasSubstr("| DR | di | 0.90 | 0.22 | 1.00 [1.00, 1.00] |"));
  EXPECT_THAT(md, HasSubstr("6 runs, 1.0 core-hours in all"));
  EXPECT_THAT(files.runs_csv, HasSubstr("di,DR,0,22,22,22,22,22,600,610,c0ffee,AMD EPYC"));
}

TEST(ReproductionReportTest, ADeviationStandsBesideItsDefaultCell) {
  ReproductionInputs inputs = Inputs();
  for (int seed = 0; seed < 2; ++seed) {
    inputs.runs.push_back(MakeRun("di", "DMA*-SH", seed, 0.0, 60.0));
    inputs.runs.push_back(MakeRun("di", "DMA*-SH [mask0.4]", seed, 0.0, 70.0));
  }
  ASSERT_OK_AND_ASSIGN(ReproductionFiles files, BuildReproductionReport(inputs, FastOptions()));
  EXPECT_THAT(files.markdown,
              HasSubstr("| di | DMA*-SH | mask0.4 | 0, 1 | 70.0 [70.0, 70.0] | "
                        "60.0 [60.0, 60.0] | +10.0 | 76 |"));
  EXPECT_THAT(files.markdown, HasSubstr("cell di / DMA*-SH rests on 2 seeds"));
}

TEST(ReproductionReportTest, TheReducedAmagoStandsInThePapersAmagoColumnUnderItsOwnName) {
  ReproductionInputs inputs = Inputs();
  PaperCell* amago = inputs.paper.add_cells();
  amago->set_env("di");
  amago->set_method("Amago");
  amago->set_aer(60);
  inputs.runs.push_back(MakeRun("di", "Amago (reduced)", 0, 0.0, 50.0));
  ASSERT_OK_AND_ASSIGN(ReproductionFiles files, BuildReproductionReport(inputs, FastOptions()));
  EXPECT_THAT(files.markdown,
              HasSubstr("| di | Amago (reduced) | 0 | 50.0 (one seed) | 60 | -10.0 | – |"));
}

// A later env (no Table 2 cell) gets its own table and stays out of Table 2, Norm. Mean and
// the headline: DR's Norm. Mean is DI's 0.20 alone, not its mean with reacher_easy's 0.50.
TEST(ReproductionReportTest, TheLaterReleasesEnvsStandApartFromTable2) {
  ReproductionInputs inputs = Inputs();
  inputs.runs.push_back(MakeRun("di", "DR", 0, 0.0, 20.0));
  inputs.runs.push_back(MakeRun("di", "DMA*-SH", 0, 0.0, 70.0));
  inputs.runs.push_back(MakeRun("reacher_easy", "DR", 0, 0.0, 500.0));
  inputs.runs.push_back(MakeRun("reacher_easy", "DR", 1, 0.0, 500.0));
  ASSERT_OK_AND_ASSIGN(ReproductionFiles files, BuildReproductionReport(inputs, FastOptions()));
  const std::string& md = files.markdown;
  EXPECT_THAT(md, HasSubstr("## The later release's environments"));
  EXPECT_THAT(md, HasSubstr("| reacher_easy | DR | 0, 1 | 500.0 [500.0, 500.0] | 0.50 | 1000.0 |"));
  EXPECT_THAT(md, Not(HasSubstr("| reacher_easy | DR | 0, 1 | 500.0 [500.0, 500.0] | – |")));
  EXPECT_THAT(md, HasSubstr("| DR | di | 0.20 |"));
  EXPECT_THAT(md, HasSubstr("| DR | di | 0.70 | 0.20 |"));  // the headline: DI alone
  // the per-cell tables still list it
  EXPECT_THAT(md, HasSubstr("| reacher_easy | DR | 2 | 500.0 ± 0.0 | 500.0 ± 0.0 | 500.0 ± 0.0 |"));
  // without a later env's run there is no such section
  inputs.runs.pop_back();
  inputs.runs.pop_back();
  ASSERT_OK_AND_ASSIGN(files, BuildReproductionReport(inputs, FastOptions()));
  EXPECT_THAT(files.markdown, Not(HasSubstr("## The later release's environments")));
}

TEST(ReproductionReportTest, ACellOfTwoConfigurationsIsRefusedUnlessAllowed) {
  ReproductionInputs inputs = Inputs();
  inputs.runs.push_back(MakeRun("di", "DR", 0, 0.0, 20.0));
  results::RunResult other = MakeRun("di", "DR", 1, 0.0, 20.0);
  other.set_config_text("sac {\n  total_steps: 200\n}\n");
  inputs.runs.push_back(other);
  EXPECT_THAT(BuildReproductionReport(inputs, FastOptions()),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("cell di / DR: seed 1 ran another configuration than seed 0 "
                                 "('  total_steps: 200' against '  total_steps: 100')")));
  // execution fields never change the numbers, so they do not split a cell
  other.set_config_text("sac {\n  total_steps: 100\n  gemm_threads: 2\n}\n");
  inputs.runs[1] = other;
  EXPECT_OK(BuildReproductionReport(inputs, FastOptions()).status());
  other.set_config_text("sac {\n  total_steps: 200\n}\n");
  inputs.runs[1] = other;
  ReproductionOptions allow = FastOptions();
  allow.allow_mixed_configs = true;
  ASSERT_OK_AND_ASSIGN(ReproductionFiles files, BuildReproductionReport(inputs, allow));
  EXPECT_THAT(files.markdown, HasSubstr("- cell di / DR: seed 1 ran another configuration"));
}

TEST(ReproductionReportTest, ARunWithoutProvenanceIsListedAndNotCounted) {
  ReproductionInputs inputs = Inputs();
  inputs.runs.push_back(MakeRun("di", "DR", 0, 0.0, 20.0));
  results::RunResult bare = MakeRun("di", "DR", 1, 0.0, 99.0);
  bare.clear_provenance();
  inputs.runs.push_back(bare);
  ASSERT_OK_AND_ASSIGN(ReproductionFiles files, BuildReproductionReport(inputs, FastOptions()));
  EXPECT_THAT(files.markdown, HasSubstr("| di | DR | 0 | 20.0 (one seed) | 22 | -2.0 | – |"));
  EXPECT_THAT(files.markdown,
              HasSubstr("- run di / DR / seed 1 has no provenance and is not counted"));
  EXPECT_THAT(files.runs_csv, Not(HasSubstr("di,DR,1,")));
}

TEST(ReproductionReportTest, ARunWithoutASetNamesIt) {
  ReproductionInputs inputs = Inputs();
  results::RunResult run = MakeRun("di", "DR", 0, 0.0, 20.0);
  for (results::Evaluation& evaluation : *run.mutable_evaluations()) {
    evaluation.mutable_sets()->RemoveLast();
  }
  inputs.runs.push_back(run);
  EXPECT_THAT(BuildReproductionReport(inputs, FastOptions()),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("run di / DR / seed 0 has no evaluation of set eval_out")));
}

}  // namespace
}  // namespace ctxrl::eval::reproduction
