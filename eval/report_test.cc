#include "eval/report.h"

#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "base/file_io.h"
#include "base/status_matchers.h"
#include "eval/results_dirs.h"
#include "eval/synthetic_results.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "results/results_io.h"
#include "results/scoring.h"

namespace ctxrl::eval {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::Contains;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;
using ::testing::StartsWith;

// A run whose set s has, at evaluation e, one context with episode returns
// {aer[s][e] - 1, aer[s][e] + 1}: the set's AER at e is exactly aer[s][e].
results::RunResult MakeRun(const std::string& env, const std::string& method, int seed,
                           const std::vector<std::vector<double>>& aer) {
  results::RunResult run;
  run.set_env(env);
  run.set_method(method);
  run.set_seed(seed);
  run.set_complete(true);
  for (size_t e = 0; e < aer[0].size(); ++e) {
    results::Evaluation* evaluation = run.add_evaluations();
    evaluation->set_step(static_cast<int64_t>(1000 * (e + 1)));
    const results::ContextSet sets[] = {results::CONTEXT_SET_TRAIN, results::CONTEXT_SET_EVAL_IN,
                                        results::CONTEXT_SET_EVAL_OUT};
    for (int s = 0; s < 3; ++s) {
      results::SetEvaluation* set = evaluation->add_sets();
      set->set_set(sets[s]);
      results::ContextReturns* context = set->add_contexts();
      context->add_episode_returns(aer[static_cast<size_t>(s)][e] - 1.0);
      context->add_episode_returns(aer[static_cast<size_t>(s)][e] + 1.0);
    }
  }
  return run;
}

// The same AER on every set.
results::RunResult FlatRun(const std::string& env, const std::string& method, int seed,
                           const std::vector<double>& aer) {
  return MakeRun(env, method, seed, {aer, aer, aer});
}

// A RunConfig of the given budget and SAC fields, one field per line as //rl:train writes it.
std::string RunConfigText(int64_t total_steps, const std::string& sac_fields = "",
                          const std::string& method = "dr") {
  return absl::StrCat("sac {\n  learning_starts: 1000\n  total_steps: ", total_steps,
                      "\n  eval_every: 5000\n  eval_episodes: 2\n", sac_fields,
                      "}\nmethod {\n  name: \"", method, "\"\n}\n");
}

results::RunResult WithConfig(results::RunResult run, const std::string& config_text) {
  run.set_config_text(config_text);
  return run;
}

// A fresh directory under the test's temporary directory.
std::string TempDir(const std::string& name) {
  const std::string dir = absl::StrCat(std::getenv("TEST_TMPDIR"), "/", name);
  ::mkdir(dir.c_str(), 0755);
  return dir;
}

bool Exists(const std::string& path) {
  struct stat info;
  return ::stat(path.c_str(), &info) == 0;
}

bool AnyHas(const std::vector<std::string>& lines, const std::string& text) {
  return std::any_of(lines.begin(), lines.end(),
                     [&](const std::string& line) { return absl::StrContains(line, text); });
}

const AerRow* FindAer(const Report& report, const std::string& env, const std::string& method,
                      const std::string& set) {
  for (const AerRow& row : report.aer) {
    if (row.env == env && row.method == method && row.set == set) return &row;
  }
  return nullptr;
}

TEST(ReportTest, AerIsMeanAndPopulationStdOfMaxOfLastTwoEvaluations) {
  std::vector<results::RunResult> runs = {
      // train scores: max(50, 30) = 50 and max(20, 70) = 70 -> mean 60, std 10
      // eval_in: max(5, 5) = 5 and max(1, 9) = 9 -> mean 7, std 2
      // eval_out: the early 90 does not count: 20 and 40 -> mean 30, std 10
      MakeRun("di", "DR", 0, {{20, 50, 30}, {3, 5, 5}, {90, 10, 20}}),
      MakeRun("di", "DR", 1, {{10, 20, 70}, {0, 1, 9}, {0, 40, 0}}),
  };
  ASSERT_OK_AND_ASSIGN(Report report, BuildReport(runs, ReportOptions{}));
  const AerRow* train = FindAer(report, "di", "DR", "train");
  ASSERT_NE(train, nullptr);
  EXPECT_DOUBLE_EQ(train->mean, 60.0);
  EXPECT_DOUBLE_EQ(train->std, 10.0);
  EXPECT_EQ(train->num_seeds, 2);
  EXPECT_DOUBLE_EQ(FindAer(report, "di", "DR", "eval_in")->mean, 7.0);
  EXPECT_DOUBLE_EQ(FindAer(report, "di", "DR", "eval_in")->std, 2.0);
  EXPECT_DOUBLE_EQ(FindAer(report, "di", "DR", "eval_out")->mean, 30.0);
  // "all": mean over sets of the means (60 + 7 + 30) / 3 and of the stds (10 + 2 + 10) / 3
  EXPECT_DOUBLE_EQ(FindAer(report, "di", "DR", "all")->mean, 97.0 / 3.0);
  EXPECT_DOUBLE_EQ(FindAer(report, "di", "DR", "all")->std, 22.0 / 3.0);
}

TEST(ReportTest, LearningCurveAveragesSeedsPerStep) {
  std::vector<results::RunResult> runs = {FlatRun("di", "DR", 0, {10, 30}),
                                          FlatRun("di", "DR", 1, {20, 50})};
  ASSERT_OK_AND_ASSIGN(Report report, BuildReport(runs, ReportOptions{}));
  std::vector<std::string> train;
  for (const CurveRow& row : report.curves) {
    if (row.set == "train") train.push_back(absl::StrCat(row.step, ":", row.mean, "±", row.std));
  }
  EXPECT_THAT(train, ElementsAre("1000:15±5", "2000:40±10"));
}

TEST(ReportTest, IqmAndPoiOverNormalisedScoreMatrix) {
  // DR: di 10 20 30 40 (/100), ode 20 40 60 80 (/200): pooled 0.1 0.1 0.2 0.2 0.3 0.3 0.4 0.4;
  // IQM drops two from each end -> 0.25; task means 0.25 0.25 -> median 0.25; gap 0.75.
  // Concat is better than DR on every run of every env -> POI 1 and 0.
  std::vector<results::RunResult> runs;
  for (int seed = 0; seed < 4; ++seed) {
    runs.push_back(FlatRun("di", "DR", seed, {10.0 * (seed + 1)}));
    runs.push_back(FlatRun("ode", "DR", seed, {20.0 * (seed + 1)}));
    runs.push_back(FlatRun("di", "Concat", seed, {60.0 + seed}));
    runs.push_back(FlatRun("ode", "Concat", seed, {150.0 + seed}));
  }
  ReportOptions options;
  options.bootstrap.reps = 500;
  ASSERT_OK_AND_ASSIGN(Report report, BuildReport(runs, options));
  EXPECT_THAT(report.methods, ElementsAre("DR", "Concat"));
  EXPECT_THAT(report.envs, ElementsAre("di", "ode"));
  ASSERT_EQ(report.iqm.size(), 6u);  // 3 sets x 2 methods
  const IqmRow& dr = report.iqm[0];
  EXPECT_EQ(dr.set, "train");
  EXPECT_EQ(dr.method, "DR");
  EXPECT_DOUBLE_EQ(dr.iqm.point, 0.25);
  EXPECT_DOUBLE_EQ(dr.median, 0.25);
  EXPECT_DOUBLE_EQ(dr.mean, 0.25);
  EXPECT_DOUBLE_EQ(dr.optimality_gap, 0.75);
  EXPECT_EQ(dr.num_runs, 4);
  EXPECT_EQ(dr.num_envs, 2);
  EXPECT_LE(dr.iqm.lower, 0.25);
  EXPECT_GE(dr.iqm.upper, 0.25);

  ASSERT_EQ(report.poi.size(), 6u);  // 3 sets x 2 ordered pairs
  for (const PoiRow& row : report.poi) {
    const double expected = row.method_x == "Concat" ? 1.0 : 0.0;
    EXPECT_EQ(row.poi.point, expected) << row.set << " " << row.method_x;
    EXPECT_EQ(row.poi.lower, expected);
    EXPECT_EQ(row.poi.upper, expected);
  }
}

TEST(ReportTest, IntervalOfAMethodDoesNotDependOnOtherMethods) {
  SyntheticOptions synthetic;
  synthetic.methods = {"DR", "Concat", "DMA"};
  synthetic.representation = false;
  std::vector<results::RunResult> two;
  std::vector<results::RunResult> three;
  for (const std::string& env : synthetic.envs) {
    for (int m = 0; m < 3; ++m) {
      for (int seed = 0; seed < 3; ++seed) {
        results::RunResult run = MakeSyntheticRun(env, m, seed, synthetic);
        if (m != 1) two.push_back(run);  // DR and DMA only
        three.push_back(run);
      }
    }
  }
  ReportOptions options;
  options.bootstrap.reps = 300;
  ASSERT_OK_AND_ASSIGN(Report a, BuildReport(two, options));
  ASSERT_OK_AND_ASSIGN(Report b, BuildReport(three, options));
  // DMA is second in `a` and third in `b`
  ASSERT_EQ(a.iqm[1].method, "DMA");
  ASSERT_EQ(b.iqm[2].method, "DMA");
  EXPECT_EQ(a.iqm[1].iqm.lower, b.iqm[2].iqm.lower);
  EXPECT_EQ(a.iqm[1].iqm.upper, b.iqm[2].iqm.upper);
}

TEST(ReportTest, EnvMissingForAMethodIsLeftOutOfIqmWithWarning) {
  std::vector<results::RunResult> runs = {
      FlatRun("di", "DR", 0, {10}), FlatRun("di", "DMA", 0, {20}),
      FlatRun("walker", "DR", 0, {500}),  // no DMA run on walker
  };
  ASSERT_OK_AND_ASSIGN(Report report, BuildReport(runs, ReportOptions{}));
  ASSERT_FALSE(report.iqm.empty());
  EXPECT_EQ(report.iqm[0].num_envs, 1);
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_THAT(report.warnings[0], HasSubstr("walker left out of IQM and POI: no runs of DMA"));
  EXPECT_NE(FindAer(report, "walker", "DR", "train"), nullptr);  // still in Table 2
}

TEST(ReportTest, UnequalSeedCountsAreTruncatedWithWarning) {
  std::vector<results::RunResult> runs = {
      FlatRun("di", "DR", 0, {10}), FlatRun("di", "DR", 1, {20}), FlatRun("ode", "DR", 0, {10})};
  ASSERT_OK_AND_ASSIGN(Report report, BuildReport(runs, ReportOptions{}));
  EXPECT_EQ(report.iqm[0].num_runs, 1);
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_THAT(report.warnings[0], HasSubstr("DR on di: 2 seeds, only the lowest 1 used"));
  // and the runs list says which runs IQM and POI used
  ASSERT_EQ(report.runs.size(), 3u);
  EXPECT_EQ(report.runs[0].seed, 0);
  EXPECT_TRUE(report.runs[0].in_iqm_poi);
  EXPECT_EQ(report.runs[1].env, "di");
  EXPECT_EQ(report.runs[1].seed, 1);
  EXPECT_FALSE(report.runs[1].in_iqm_poi);
  EXPECT_EQ(report.runs[1].score_train, 20);
  EXPECT_TRUE(report.runs[2].in_iqm_poi);
}

TEST(ReportTest, RejectsUnknownEnvAndMissingSet) {
  EXPECT_THAT(BuildReport({FlatRun("cartpol", "DR", 0, {1})}, ReportOptions{}),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("known: di")));
  results::RunResult no_eval_out = FlatRun("di", "DR", 0, {1});
  no_eval_out.mutable_evaluations(0)->mutable_sets()->RemoveLast();
  EXPECT_THAT(BuildReport({no_eval_out}, ReportOptions{}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("run (di, DR, seed 0) has no evaluation of set eval_out")));
  EXPECT_THAT(BuildReport({}, ReportOptions{}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("no complete runs")));
}

TEST(ReportTest, RepresentationProbeRanksSyntheticMethods) {
  SyntheticOptions synthetic;
  synthetic.envs = {"cartpole"};
  synthetic.seeds = 2;
  std::vector<results::RunResult> runs;
  for (int m = 0; m < 3; ++m) {
    for (int seed = 0; seed < 2; ++seed)
      runs.push_back(MakeSyntheticRun("cartpole", m, seed, synthetic));
  }
  ReportOptions options;
  options.bootstrap.reps = 200;
  ASSERT_OK_AND_ASSIGN(Report report, BuildReport(runs, options));
  ASSERT_EQ(report.probes.size(), 3u);
  EXPECT_EQ(report.probes[0].method, "DR");
  EXPECT_EQ(report.probes[2].method, "DMA*-SH");
  EXPECT_LT(report.probes[0].r2_mean, report.probes[2].r2_mean);
  EXPECT_EQ(report.probes[0].num_runs, 2);
  for (const ProbeRow& probe : report.probes) {
    EXPECT_EQ(probe.context_names, (std::vector<std::string>{"mass", "actuator_factor"}));
    ASSERT_EQ(probe.r2_per_context.size(), 2u);
    // r2_mean is the mean over runs of each run's average over dimensions: the same number
    EXPECT_NEAR((probe.r2_per_context[0] + probe.r2_per_context[1]) / 2, probe.r2_mean, 1e-12)
        << probe.method;
  }
  // one t-SNE embedding per (env, method): contexts x z_samples points each
  EXPECT_EQ(report.tsne.size(), 3u * 4u * 50u);
}

TEST(ReportTest, WritesEveryTable) {
  SyntheticOptions synthetic;
  synthetic.seeds = 3;
  std::vector<results::RunResult> runs;
  for (const std::string& env : synthetic.envs) {
    for (int m = 0; m < 3; ++m) {
      for (int seed = 0; seed < 3; ++seed)
        runs.push_back(MakeSyntheticRun(env, m, seed, synthetic));
    }
  }
  ReportOptions options;
  options.bootstrap.reps = 200;
  options.tsne_max_points = 100;
  ASSERT_OK_AND_ASSIGN(Report report, BuildReport(runs, options));
  const std::string dir = std::getenv("TEST_TMPDIR");
  ASSERT_OK(WriteReport(report, dir));
  for (const char* name : {"aer.csv", "iqm.csv", "poi.csv", "learning_curves.csv",
                           "representation.csv", "tsne.csv", "runs.csv"}) {
    ASSERT_OK_AND_ASSIGN(std::string csv, ReadFile(absl::StrCat(dir, "/", name)));
    EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 1) << name;
  }
  ASSERT_OK_AND_ASSIGN(std::string aer_md, ReadFile(dir + "/aer.md"));
  // the best synthetic method is bold in every row
  EXPECT_THAT(aer_md, HasSubstr("| Env | DR | DMA | DMA*-SH |"));
  EXPECT_THAT(aer_md, HasSubstr("*Norm. Mean*"));
  EXPECT_THAT(aer_md, HasSubstr("## eval_out"));
  ASSERT_OK_AND_ASSIGN(std::string iqm_csv, ReadFile(dir + "/iqm.csv"));
  EXPECT_THAT(iqm_csv, StartsWith("set,method,iqm,iqm_lower,iqm_upper,"));
  ASSERT_OK_AND_ASSIGN(std::string poi_md, ReadFile(dir + "/poi.md"));
  EXPECT_THAT(poi_md, HasSubstr("| DMA*-SH | 1.00 [1.00, 1.00] | 1.00 [1.00, 1.00] | – |"));
  ASSERT_OK_AND_ASSIGN(std::string warnings, ReadFile(dir + "/warnings.txt"));
  EXPECT_EQ(warnings, "");
}

TEST(ReportTest, OneSeedRunWarnsThatItsIqmRestsOnFewerThanThreeSeeds) {
  results::RunResult run = WithConfig(FlatRun("di", "DR", 0, {80.7}), RunConfigText(20000));
  ReportOptions options;
  options.bootstrap.reps = 100;
  ASSERT_OK_AND_ASSIGN(Report report, BuildReport({run}, options));
  // the CI of one seed is the point: the report says so instead of drawing it as an interval
  EXPECT_EQ(report.iqm[0].iqm.lower, report.iqm[0].iqm.upper);
  EXPECT_THAT(report.warnings, IsEmpty());  // what eval/reproduction copies is unchanged
  ASSERT_EQ(report.evidence_warnings.size(), 1u);
  EXPECT_THAT(report.evidence_warnings[0],
              HasSubstr("IQM, POI and performance profiles of DR rest on 1 seed per env "
                        "(fewer than 3): their intervals collapse to the point"));
  const std::string dir = TempDir("one_seed");
  ASSERT_OK(WriteReport(report, dir));
  ASSERT_OK_AND_ASSIGN(std::string warnings, ReadFile(dir + "/warnings.txt"));
  EXPECT_THAT(warnings, HasSubstr("rest on 1 seed per env"));
  ASSERT_OK_AND_ASSIGN(std::string index, ReadFile(dir + "/index.md"));
  EXPECT_THAT(index, HasSubstr("**1 warning**"));
  EXPECT_THAT(index, HasSubstr("- IQM, POI and performance profiles of DR rest on 1 seed"));
  EXPECT_THAT(index, HasSubstr("Every run whose config parsed: learning_starts 1000, total_steps "
                               "20000, eval_every 5000, eval_episodes 2"));
  EXPECT_THAT(index, HasSubstr("| di | 1 (0) |"));
  // every table says what produced it under its title
  for (const char* table : {"aer.md", "iqm.md", "poi.md"}) {
    ASSERT_OK_AND_ASSIGN(std::string md, ReadFile(absl::StrCat(dir, "/", table)));
    const std::vector<std::string> lines = absl::StrSplit(md, '\n');
    ASSERT_GE(lines.size(), 3u) << table;
    EXPECT_EQ(lines[2],
              "*Runs:* learning_starts 1000, total_steps 20000, eval_every 5000, eval_episodes 2 "
              "· SAC at its defaults, each method its own part · 1 seed (0) per env × method · "
              "details in [index.md](index.md).")
        << table;
  }
}

TEST(ReportTest, RunsOfOneEnvWithDifferentBudgetsWarnNamingTheRuns) {
  std::vector<results::RunResult> runs;
  for (int seed = 0; seed < 3; ++seed) {
    runs.push_back(WithConfig(FlatRun("di", "DR", seed, {10}), RunConfigText(20000)));
    runs.push_back(WithConfig(FlatRun("di", "DMA", seed, {20}),
                              RunConfigText(seed == 2 ? 25000 : 20000, "", "dma")));
    // another env may run longer (the paper's ball_in_cup and walker do): no warning
    runs.push_back(WithConfig(FlatRun("walker", "DR", seed, {10}), RunConfigText(200000)));
    runs.push_back(WithConfig(FlatRun("walker", "DMA", seed, {20}), RunConfigText(200000)));
  }
  ReportOptions options;
  options.bootstrap.reps = 100;
  ASSERT_OK_AND_ASSIGN(Report report, BuildReport(runs, options));
  ASSERT_EQ(report.evidence_warnings.size(), 1u) << absl::StrJoin(report.evidence_warnings, "\n");
  EXPECT_EQ(report.evidence_warnings[0],
            "runs on di differ in budget, and Table 2's di row and the IQM's di column set them "
            "side by side: total_steps 20000 (di / DR seeds 0–2; di / DMA seeds 0, 1) against "
            "total_steps 25000 (di / DMA seed 2)");
  const std::string dir = TempDir("mixed_budgets");
  ASSERT_OK(WriteReport(report, dir));
  ASSERT_OK_AND_ASSIGN(std::string aer, ReadFile(dir + "/aer.md"));
  EXPECT_THAT(aer, HasSubstr("*Runs:* budgets differ within an env (index.md, Warnings)"));
  ASSERT_OK_AND_ASSIGN(std::string index, ReadFile(dir + "/index.md"));
  EXPECT_THAT(index, HasSubstr("| di | DMA | learning_starts 1000, total_steps 25000, eval_every "
                               "5000, eval_episodes 2 | 2 |"));
  ASSERT_OK_AND_ASSIGN(std::string warnings, ReadFile(dir + "/warnings.txt"));
  EXPECT_THAT(warnings, HasSubstr("total_steps 25000 (di / DMA seed 2)"));
}

TEST(ReportTest, RunsOfOneCellWithDifferentConfigsWarnButExecutionFieldsDoNot) {
  std::vector<results::RunResult> runs = {
      WithConfig(FlatRun("di", "DR", 0, {10}),
                 RunConfigText(20000, "  critic_learning_rate: 0.001\n")),
      // gemm_threads never changes a run's numbers
      WithConfig(FlatRun("di", "DR", 1, {10}),
                 RunConfigText(20000, "  critic_learning_rate: 0.001\n  gemm_threads: 2\n")),
      WithConfig(FlatRun("di", "DR", 2, {10}), RunConfigText(20000)),
      // a config that does not parse
      WithConfig(FlatRun("di", "DR", 3, {10}), "total_steps: \"many\""),
  };
  ASSERT_OK_AND_ASSIGN(Report report, BuildReport(runs, ReportOptions{}));
  EXPECT_THAT(report.evidence_warnings,
              Contains(HasSubstr("the configs of 1 run do not parse as a contextual.RunConfig")));
  EXPECT_TRUE(AnyHas(report.evidence_warnings, "do not parse") &&
              AnyHas(report.evidence_warnings,
                     "so their budget and settings are unknown: "
                     "di / DR seed 3"));
  EXPECT_THAT(report.evidence_warnings,
              Contains("runs of di / DR differ in configuration beyond the budget: config texts "
                       "differ between seeds 0, 1; seed 2; seed 3"));
  // among parsed runs alone the difference is named
  runs.pop_back();
  ASSERT_OK_AND_ASSIGN(report, BuildReport(runs, ReportOptions{}));
  EXPECT_THAT(report.evidence_warnings,
              Contains("runs of di / DR differ in configuration beyond the budget: "
                       "critic_learning_rate 0.001 (seeds 0, 1) against critic_learning_rate "
                       "0.0003 (seed 2)"));
  runs.pop_back();
  ASSERT_OK_AND_ASSIGN(report, BuildReport(runs, ReportOptions{}));
  EXPECT_FALSE(AnyHas(report.evidence_warnings, "differ in configuration"))
      << absl::StrJoin(report.evidence_warnings, "\n");
}

TEST(ReportTest, IndexStatesTheLearningRatesThatDifferBetweenMethods) {
  std::vector<results::RunResult> runs;
  for (int seed = 0; seed < 3; ++seed) {
    runs.push_back(WithConfig(
        FlatRun("di", "DR", seed, {10}),
        RunConfigText(20000, "  critic_learning_rate: 0.001\n  alpha_learning_rate: 0.001\n")));
    runs.push_back(
        WithConfig(FlatRun("di", "DMA*-SH", seed, {20}),
                   "sac {\n  learning_starts: 1000\n  total_steps: 20000\n  eval_every: 5000\n"
                   "  eval_episodes: 2\n  alpha_learning_rate: 0.001\n}\nmethod {\n"
                   "  name: \"dma_star_sh\"\n  context_use: CONTEXT_USE_SHARED_HYPERNETWORK\n"
                   "  encoder {\n    mask_rate: 0.4\n    z_dim: 8\n  }\n}\n"));
  }
  ReportOptions options;
  options.bootstrap.reps = 100;
  ASSERT_OK_AND_ASSIGN(Report report, BuildReport(runs, options));
  EXPECT_THAT(report.evidence_warnings, IsEmpty());
  ASSERT_EQ(report.setup.settings.size(), 2u);
  EXPECT_EQ(report.setup.settings[0].field, "critic_learning_rate");
  EXPECT_THAT(report.setup.settings[0].values, ElementsAre("0.001", "0.0003"));
  const std::string dir = TempDir("learning_rates");
  ASSERT_OK(WriteReport(report, dir));
  ASSERT_OK_AND_ASSIGN(std::string index, ReadFile(dir + "/index.md"));
  EXPECT_THAT(index, HasSubstr("| Setting | Default | DR | DMA*-SH |"));
  EXPECT_THAT(index, HasSubstr("| critic_learning_rate | 0.0003 | 0.001 | 0.0003 |"));
  EXPECT_THAT(index, HasSubstr("| alpha_learning_rate | 0.0003 | 0.001 | 0.001 |"));
  // z_dim 8 is the default: not stated
  EXPECT_THAT(index, HasSubstr("- **DMA\\*-SH**: dma_star_sh: context_use "
                               "CONTEXT_USE_SHARED_HYPERNETWORK, encoder.mask_rate 0.4\n"));
  ASSERT_OK_AND_ASSIGN(std::string iqm, ReadFile(dir + "/iqm.md"));
  EXPECT_THAT(iqm, HasSubstr("SAC beyond its defaults: alpha_learning_rate 0.001; "
                             "critic_learning_rate differs between methods"));
}

TEST(ReportTest, HeatmapHoldsEachContextsMeanAtTheLastEvaluation) {
  SyntheticOptions synthetic;
  synthetic.representation = false;
  const results::RunResult run = MakeSyntheticRun("cartpole", 1, 0, synthetic);
  // the same run compacted: per-context means, as the reproduction ledger keeps them
  results::RunResult compacted = run;
  compacted.set_seed(1);
  for (results::Evaluation& evaluation : *compacted.mutable_evaluations()) {
    for (results::SetEvaluation& set : *evaluation.mutable_sets()) {
      for (results::ContextReturns& context : *set.mutable_contexts()) {
        context.set_mean_return(results::ContextMeanReturn(context));
        context.set_num_episodes(context.episode_returns_size());
        context.clear_episode_returns();
      }
    }
  }
  ReportOptions options;
  options.bootstrap.reps = 50;
  for (const std::vector<results::RunResult>& runs :
       {std::vector<results::RunResult>{run}, std::vector<results::RunResult>{run, compacted}}) {
    ASSERT_OK_AND_ASSIGN(Report report, BuildReport(runs, options));
    const results::Evaluation& last = run.evaluations(run.evaluations_size() - 1);
    ASSERT_EQ(report.heatmap.size(), 3u * synthetic.contexts);
    size_t row = 0;
    for (const results::SetEvaluation& set : last.sets()) {
      for (const results::ContextReturns& context : set.contexts()) {
        const HeatmapRow& cell = report.heatmap[row++];
        EXPECT_EQ(cell.set, results::ContextSetName(set.set()));
        EXPECT_EQ(cell.context_index, context.context_index());
        EXPECT_EQ(cell.step, last.step());
        EXPECT_THAT(cell.names, ElementsAre("mass", "actuator_factor"));
        EXPECT_EQ(cell.values[0], context.values(0).value());
        // the compacted copy has the same means, so two seeds agree exactly
        EXPECT_NEAR(cell.mean_return, results::ContextMeanReturn(context), 1e-12);
        EXPECT_NEAR(cell.std_return, 0.0, 1e-12);
        EXPECT_EQ(cell.num_seeds, static_cast<int>(runs.size()));
      }
    }
    // and the CSV carries them
    const std::string dir = TempDir(absl::StrCat("heatmap", runs.size()));
    ASSERT_OK(WriteReport(report, dir));
    ASSERT_OK_AND_ASSIGN(std::string csv, ReadFile(dir + "/heatmap.csv"));
    const std::vector<std::string> lines = absl::StrSplit(csv, '\n', absl::SkipEmpty());
    ASSERT_EQ(lines.size(), 1 + report.heatmap.size());
    EXPECT_EQ(lines[0],
              "env,method,set,context_index,context,param_x,x,param_y,y,step,mean_return,"
              "std_return,num_seeds");
    const results::ContextReturns& first = last.sets(0).contexts(0);
    EXPECT_EQ(lines[1], absl::StrCat("cartpole,DMA,train,0,mass=0.5;actuator_factor=1,mass,0.5,"
                                     "actuator_factor,1,20000,",
                                     absl::StrFormat("%.10g", results::ContextMeanReturn(first)),
                                     ",0,", runs.size()));
  }
}

TEST(ReportTest, PerformanceProfileStartsAtOneAndNeverRises) {
  SyntheticOptions synthetic;
  synthetic.representation = false;
  std::vector<results::RunResult> runs;
  for (const std::string& env : synthetic.envs) {
    for (int m = 0; m < 3; ++m) {
      for (int seed = 0; seed < 4; ++seed)
        runs.push_back(MakeSyntheticRun(env, m, seed, synthetic));
    }
  }
  ReportOptions options;
  options.bootstrap.reps = 300;
  options.profile_thresholds = 21;
  ASSERT_OK_AND_ASSIGN(Report report, BuildReport(runs, options));
  ASSERT_EQ(report.profiles.size(), 3u * 3u * 21u);  // sets x methods x thresholds
  std::map<std::pair<std::string, std::string>, std::vector<const ProfileRow*>> curves;
  for (const ProfileRow& row : report.profiles) curves[{row.set, row.method}].push_back(&row);
  for (const auto& [key, curve] : curves) {
    ASSERT_EQ(curve.size(), 21u);
    EXPECT_EQ(curve.front()->tau, 0.0);
    EXPECT_EQ(curve.back()->tau, 1.0);
    EXPECT_EQ(curve.front()->fraction, 1.0) << key.first << " " << key.second;
    EXPECT_EQ(curve.back()->fraction, 0.0);
    for (size_t t = 0; t < curve.size(); ++t) {
      EXPECT_LE(curve[t]->lower, curve[t]->fraction);
      EXPECT_GE(curve[t]->upper, curve[t]->fraction);
      if (t > 0) {
        EXPECT_LE(curve[t]->fraction, curve[t - 1]->fraction);
      }
      EXPECT_EQ(curve[t]->num_runs, 4);
      EXPECT_EQ(curve[t]->num_envs, 3);
    }
  }
  // the better synthetic method's profile lies above the worse one's
  double area_dr = 0, area_best = 0;
  for (const ProfileRow& row : report.profiles) {
    if (row.set != "train") continue;
    if (row.method == "DR") area_dr += row.fraction;
    if (row.method == "DMA*-SH") area_best += row.fraction;
  }
  EXPECT_LT(area_dr, area_best);
  EXPECT_THAT(FractionsAbove(ScoreMatrix::Constant(2, 2, 0.5), {0.0, 0.5, 0.49}),
              ElementsAre(1.0, 0.0, 1.0));
}

TEST(ReportTest, DiagnosticsOfRunsThatHaveThemAndACountOfThoseWithout) {
  SyntheticOptions synthetic;
  synthetic.representation = false;
  results::RunResult with = MakeSyntheticRun("di", 2, 0, synthetic);
  results::RunResult without = MakeSyntheticRun("di", 2, 1, synthetic);
  without.clear_diagnostics();  // a result from before diagnostics existed
  results::RunResult malformed = MakeSyntheticRun("di", 2, 2, synthetic);
  malformed.mutable_diagnostics()->mutable_values()->RemoveLast();
  ReportOptions options;
  options.bootstrap.reps = 50;
  ASSERT_OK_AND_ASSIGN(Report report, BuildReport({with, without, malformed}, options));
  ASSERT_EQ(report.diagnostics.size(), 1u);
  EXPECT_EQ(report.runs_without_diagnostics, 2);
  EXPECT_THAT(report.evidence_warnings,
              Contains(HasSubstr("run (di, DMA*-SH, seed 2) has 199 diagnostics values; "
                                 "expected updates x names = 20 x 10")));
  const std::string dir = TempDir("diagnostics");
  ASSERT_OK(WriteReport(report, dir));
  ASSERT_OK_AND_ASSIGN(std::string csv, ReadFile(dir + "/diagnostics.csv"));
  const std::vector<std::string> lines = absl::StrSplit(csv, '\n', absl::SkipEmpty());
  ASSERT_EQ(lines.size(), 1u + 20u * 10u);
  EXPECT_EQ(lines[0], "env,method,seed,update,name,value");
  EXPECT_EQ(lines[1], absl::StrCat("di,DMA*-SH,0,1000,critic_loss,",
                                   absl::StrFormat("%.10g", with.diagnostics().values(0))));
  EXPECT_EQ(lines[2], "di,DMA*-SH,0,1000,critic1_loss,nan");  // not measured
  ASSERT_OK_AND_ASSIGN(std::string index, ReadFile(dir + "/index.md"));
  EXPECT_THAT(index, HasSubstr("1 run carries training diagnostics (in diagnostics.csv); 2 runs "
                               "have none"));
}

TEST(ReportTest, IndexLinksEveryTableAndOnlyFilesThatExist) {
  SyntheticOptions synthetic;
  synthetic.seeds = 3;
  synthetic.z_samples = 10;
  std::vector<results::RunResult> runs;
  for (const std::string& env : synthetic.envs) {
    for (int m = 0; m < 3; ++m) {
      for (int seed = 0; seed < 3; ++seed)
        runs.push_back(MakeSyntheticRun(env, m, seed, synthetic));
    }
  }
  ReportOptions options;
  options.bootstrap.reps = 100;
  options.tsne_max_points = 0;  // the probe alone: t-SNE is slow and under test elsewhere
  ASSERT_OK_AND_ASSIGN(Report report, BuildReport(runs, options));
  EXPECT_THAT(report.evidence_warnings, IsEmpty());
  const std::string dir = TempDir("index");
  ReportSources sources;
  sources.results_dirs = {"/runs/a", "/runs/b"};
  sources.num_skipped = 2;
  ASSERT_OK(WriteFileAtomically(dir + "/skipped.txt", "skipped x: y\nskipped z: w\n"));
  ASSERT_OK(WriteReport(report, dir, sources));
  ASSERT_OK_AND_ASSIGN(std::string index, ReadFile(dir + "/index.md"));
  EXPECT_THAT(index, StartsWith("# Report on 27 runs: 3 envs × 3 methods\n\nRead from /runs/a, "
                                "/runs/b (2 files skipped, listed in [skipped.txt](skipped.txt))."
                                " No warnings.\n"));
  std::vector<std::string> linked;
  for (absl::string_view rest = index; rest.find("](") != absl::string_view::npos;) {
    rest.remove_prefix(rest.find("](") + 2);
    linked.emplace_back(rest.substr(0, rest.find(')')));
  }
  for (const std::string& file : linked) EXPECT_TRUE(Exists(dir + "/" + file)) << file;
  for (const char* table : {"aer.md", "aer.csv", "iqm.md", "poi.md", "learning_curves.csv",
                            "representation.md", "tsne.csv", "heatmap.csv", "profiles.csv",
                            "diagnostics.csv", "runs.csv", "warnings.txt", "skipped.txt"}) {
    EXPECT_THAT(linked, Contains(table));
  }
  // no figure is linked before eval/plot_results.py has drawn one
  EXPECT_THAT(linked, Not(Contains(HasSubstr(".png"))));
  EXPECT_THAT(index, HasSubstr("Not drawn: `python3 eval/plot_results.py"));
}

TEST(ReportTest, SeveralResultsDirectoriesTakeARunOnceAndRefuseTwoDifferentOnes) {
  SyntheticOptions synthetic;
  synthetic.representation = false;
  const std::string a = TempDir("dir_a"), b = TempDir("dir_b"), c = TempDir("dir_c");
  const results::RunResult run = MakeSyntheticRun("di", 0, 0, synthetic);
  ASSERT_OK(results::WriteRunResultToDir(run, a).status());
  ASSERT_OK(results::WriteRunResultToDir(MakeSyntheticRun("di", 0, 1, synthetic), a).status());
  // b: the same seed-0 run, alike, and one of its own
  ASSERT_OK(results::WriteRunResultToDir(run, b).status());
  ASSERT_OK(results::WriteRunResultToDir(MakeSyntheticRun("di", 1, 0, synthetic), b).status());
  ASSERT_OK_AND_ASSIGN(ResultsDirs both, ReadResultsDirs({a, b}));
  ASSERT_EQ(both.runs.size(), 3u);
  EXPECT_EQ(both.num_identical, 1);
  EXPECT_EQ(both.run_paths[1], a + "/di__DR__seed0.runresult.pb");  // after (di, DMA, 0)
  EXPECT_THAT(both.skipped_report,
              HasSubstr(absl::StrCat("skipped ", b,
                                     "/di__DR__seed0.runresult.pb: identical: the "
                                     "same run as '",
                                     a, "/di__DR__seed0.runresult.pb'")));
  // c: another run of (di, DR, seed 0)
  results::RunResult other = run;
  other.set_wall_time_seconds(run.wall_time_seconds() + 1);
  ASSERT_OK(results::WriteRunResult(other, c + "/rerun.runresult.pb"));
  EXPECT_THAT(ReadResultsDirs({a, c}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr(absl::StrCat("run (di, DR, seed 0) is in both '", a,
                                              "/di__DR__seed0.runresult.pb' and '", c,
                                              "/rerun.runresult.pb', and they differ"))));
  EXPECT_THAT(ReadResultsDirs({a, a}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("is given twice")));
}

}  // namespace
}  // namespace ctxrl::eval
