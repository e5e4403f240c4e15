#include "eval/report.h"

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "base/status_matchers.h"
#include "eval/synthetic_results.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "results/results_io.h"

namespace ctxrl::eval {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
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
  for (const char* name :
       {"aer.csv", "iqm.csv", "poi.csv", "learning_curves.csv", "representation.csv", "tsne.csv",
        "runs.csv"}) {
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

}  // namespace
}  // namespace ctxrl::eval
