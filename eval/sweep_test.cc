#include "eval/sweep.h"

#include <string>
#include <utility>
#include <vector>

#include "base/file_io.h"
#include "base/status_matchers.h"
#include "base/text_proto.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::eval {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::HasSubstr;

constexpr char kSweep[] = R"pb(
  envs: "di"
  envs: "walker"
  methods: "dr"
  methods: "dma_star_sh"
  seeds: [0, 1]
  common { evaluation { episodes: 5 } }
  variants { name: "" }
  variants {
    name: "mask 0.4"
    config { method { encoder { mask_rate: 0.4 } } }
  }
)pb";

TEST(SweepTest, PlansEveryEnvMethodSeedAndVariantWithItsLabelAndConfig) {
  ASSERT_OK_AND_ASSIGN(Sweep sweep, ParseSweep(kSweep));
  ASSERT_OK_AND_ASSIGN(std::vector<PlannedRun> runs, PlanSweep(sweep));
  ASSERT_EQ(runs.size(), 2u * 2 * 2 * 2);
  const PlannedRun& masked = runs[7];  // di, dma_star_sh, seed 1, "mask 0.4"
  EXPECT_EQ(masked.env, "di");
  EXPECT_EQ(masked.method, "dma_star_sh");
  EXPECT_EQ(masked.label, "DMA*-SH [mask 0.4]");
  EXPECT_EQ(masked.seed, 1);
  EXPECT_EQ(masked.config.name(), "dma_star_sh");
  EXPECT_EQ(masked.config.method().encoder().mask_rate(), 0.4);
  // the rest of the preset is kept, and the common part applies
  EXPECT_EQ(masked.config.method().context_use(), contextual::CONTEXT_USE_SHARED_HYPERNETWORK);
  EXPECT_EQ(masked.config.evaluation().episodes(), 5);
  EXPECT_FALSE(masked.overrides.has_name());
  EXPECT_EQ(runs[6].label, "DMA*-SH");
  // the reference's longer budget for walker, the paper's for DI
  EXPECT_EQ(runs[8].env, "walker");
  EXPECT_EQ(runs[8].config.schedule().total_steps(), 200000);
  EXPECT_EQ(runs[0].config.schedule().total_steps(), 100000);
}

TEST(SweepTest, ReferenceBudgetsAreLongerForTheMujocoTasksOfTheReference) {
  for (const char* env : {"ball_in_cup", "walker", "reacher_easy", "reacher_hard", "cheetah_run"}) {
    EXPECT_EQ(ReferenceTotalSteps(env), 200000) << env;
  }
  for (const char* env : {"di", "di_friction", "ode", "cartpole"}) {
    EXPECT_EQ(ReferenceTotalSteps(env), 100000) << env;
  }
  EXPECT_EQ(ReferenceTotalSteps("walker2d"), 500000);
  EXPECT_EQ(ReferenceTotalSteps("hopper"), 500000);
  for (const char* grid : {"eval/sweeps/walker2d.pbtxt", "eval/sweeps/hopper.pbtxt"}) {
    SCOPED_TRACE(grid);
    ASSERT_OK_AND_ASSIGN(const std::string text, ReadFile(grid));
    ASSERT_OK_AND_ASSIGN(const Sweep sweep, ParseSweep(text));
    ASSERT_OK_AND_ASSIGN(const std::vector<PlannedRun> runs, PlanSweep(sweep));
    for (const PlannedRun& run : runs) {
      EXPECT_EQ(run.config.schedule().total_steps(), 500000) << run.env << " " << run.method;
    }
  }
  for (const char* grid : {"eval/sweeps/reacher.pbtxt", "eval/sweeps/cheetah.pbtxt"}) {
    SCOPED_TRACE(grid);
    ASSERT_OK_AND_ASSIGN(const std::string text, ReadFile(grid));
    ASSERT_OK_AND_ASSIGN(const Sweep sweep, ParseSweep(text));
    ASSERT_OK_AND_ASSIGN(const std::vector<PlannedRun> runs, PlanSweep(sweep));
    for (const PlannedRun& run : runs) {
      EXPECT_EQ(run.config.schedule().total_steps(), 200000) << run.env << " " << run.method;
      EXPECT_EQ(run.overrides.schedule().total_steps(), 200000) << run.env << " " << run.method;
    }
  }
}

TEST(SweepTest, ASweepInTheOldConfigFormatPlansTheSameRuns) {
  std::string old = kSweep;
  const std::string common = "common { evaluation { episodes: 5 } }";
  old.replace(old.find(common), common.size(), "common { sac { eval_episodes: 5 } }");
  ASSERT_OK_AND_ASSIGN(Sweep converted, ParseSweep(old));
  ASSERT_OK_AND_ASSIGN(Sweep current, ParseSweep(kSweep));
  EXPECT_EQ(converted.SerializeAsString(), current.SerializeAsString());
  // a field of the old format inside a new-format sweep says where it went
  EXPECT_THAT(ParseSweep("envs: 'di'\nmethods: 'dr'\nseeds: 0\n"
                         "common { schedule { } sac { eval_episodes: 2 } }")
                  .status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("`sac { ... }` is the old format")));
}

TEST(SweepTest, MissingRunsAreThoseWithoutAResultByEnvLabelAndSeed) {
  ASSERT_OK_AND_ASSIGN(Sweep sweep, ParseSweep(kSweep));
  ASSERT_OK_AND_ASSIGN(std::vector<PlannedRun> runs, PlanSweep(sweep));
  std::vector<results::RunResult> complete;
  for (size_t i = 0; i < runs.size(); ++i) {
    if (i == 3 || i == 7) continue;
    results::RunResult result;
    result.set_env(runs[i].env);
    result.set_method(runs[i].label);
    result.set_seed(runs[i].seed);
    complete.push_back(result);
  }
  const std::vector<PlannedRun> missing = MissingRuns(runs, complete);
  ASSERT_EQ(missing.size(), 2u);
  EXPECT_EQ(missing[1].label, "DMA*-SH [mask 0.4]");
  EXPECT_EQ(MissingRunsReport(missing, runs.size()),
            "2 of 16 runs of the sweep are missing:\n  di / DR [mask 0.4] / seed 1\n"
            "  di / DMA*-SH [mask 0.4] / seed 1\n");
  EXPECT_EQ(MissingRunsReport({}, 16), "all 16 runs of the sweep are here\n");
}

TEST(SweepTest, BadEntriesNameTheirLine) {
  EXPECT_THAT(ParseSweep("envs: 'di'\nenvs: 'cartpol'\nmethods: 'dr'\nseeds: 0").status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("line 2: unknown env 'cartpol'; known:")));
  EXPECT_THAT(ParseSweep("envs: 'di'\nmethods: 'dr'\nmethods: 'dma_strar'\nseeds: 0").status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("line 3: unknown method 'dma_strar'")));
  EXPECT_THAT(ParseSweep("envs: 'di'\nmethods: 'dr'\nseeds: 0\nvariants { nmae: 'x' }").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("line 4")));
  EXPECT_THAT(
      ParseSweep("envs: 'di'\nmethods: 'dr'\nseeds: [0, 0]").status(),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("seed 0 is negative or repeated")));
  EXPECT_THAT(
      ParseSweep("envs: 'di'\nmethods: 'dr'\nseeds: 0\n"
                 "variants { name: 'bad' config { method { encoder { mask_rate: 2 } } } }")
          .status(),
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr("line 4: variant 'bad' over the dr preset on di: "
                         "MethodConfig.encoder.mask_rate = 2")));
  // found by //eval:sweep_fuzz_test: a common part that no run can use, without variants
  EXPECT_THAT(ParseSweep("envs: 'di'\nmethods: 'dr'\nseeds: 0\n"
                         "common { evaluation { episodes: 0 } }")
                  .status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("line 4: common config over the dr preset on di: ")));
  EXPECT_THAT(ParseSweep("methods: 'dr'\nseeds: 0").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("at least one env")));
}

TEST(SweepTest, EveryCommittedPresetPlansItsRuns) {
  const std::pair<const char*, size_t> presets[] = {
      {"smoke", 2 * 3 * 2},    {"main", 6 * 7 * 10},  {"amago", 6 * 10},
      {"mask_ratios", 0},      {"dma_star_norms", 0}, {"dma_star_sh_norms", 0},
      {"reacher", 2 * 7 * 10}, {"cheetah", 7 * 10},   {"walker2d", 7 * 10},
      {"hopper", 7 * 10}};
  for (const auto& [name, runs] : presets) {
    SCOPED_TRACE(name);
    ASSERT_OK_AND_ASSIGN(const std::string text,
                         ReadFile(std::string("eval/sweeps/") + name + ".pbtxt"));
    ASSERT_OK_AND_ASSIGN(const Sweep sweep, ParseSweep(text));
    ASSERT_OK_AND_ASSIGN(const std::vector<PlannedRun> planned, PlanSweep(sweep));
    if (runs > 0) {
      EXPECT_EQ(planned.size(), runs);
    }
    EXPECT_FALSE(planned.empty());
  }
}

}  // namespace
}  // namespace ctxrl::eval
