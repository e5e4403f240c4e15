#include "eval/oracle/ode_oracle.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "base/status_matchers.h"
#include "envs/env.h"
#include "envs/ode.h"
#include "eval/oracle/alternatives.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::eval::oracle {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::HasSubstr;

const OdeModel kModels[] = {{1.0, 0.0},  {5.0, 0.0},     {-4.9, 3.2}, {0.2, -4.7},
                            {0.05, 9.8}, {-10.0, -10.0}, {0.0, 0.0},  {3.0, -1.4}};

TEST(OdeOracleTest, RateRangeIsTheRangeOverTheActionSquare) {
  for (const OdeModel& model : kModels) {
    double lo = 0.0, hi = 0.0;
    for (int i = -200; i <= 200; ++i) {
      for (int j = -200; j <= 200; ++j) {
        const double rate = model.Rate(i / 200.0, j / 200.0);
        lo = std::min(lo, rate);
        hi = std::max(hi, rate);
      }
    }
    SCOPED_TRACE(::testing::Message() << "c0 " << model.c0 << " c1 " << model.c1);
    // the grid's extremes lie inside the exact range, and within a grid cell of its ends
    EXPECT_LE(model.MinRate(), lo + 1e-12);
    EXPECT_GE(model.MaxRate(), hi - 1e-12);
    EXPECT_NEAR(model.MinRate(), lo, 1e-3);
    EXPECT_NEAR(model.MaxRate(), hi, 1e-3);
  }
}

TEST(OdeOracleTest, ActionForGivesTheRequestedRateWithinTheBounds) {
  for (const OdeModel& model : kModels) {
    for (double fraction : {-1.0, -0.7, -0.3, -1e-9, 0.0, 0.25, 0.6, 1.0}) {
      const double rate = fraction < 0 ? -fraction * model.MinRate() : fraction * model.MaxRate();
      const std::vector<double> a = model.ActionFor(rate);
      ASSERT_EQ(a.size(), 2u);
      EXPECT_LE(std::abs(a[0]), 1.0);
      EXPECT_LE(std::abs(a[1]), 1.0);
      EXPECT_NEAR(model.Rate(a[0], a[1]), rate, 1e-13)
          << "c0 " << model.c0 << " c1 " << model.c1 << " rate " << rate;
    }
  }
}

// An episode of `controller` in the ODE env under `model`'s context from reset `seed`; the
// states after each step in `xs`.
double Episode(const OdeModel& model, uint64_t seed, Controller& controller,
               std::vector<double>* xs = nullptr) {
  envs::Ode env;
  EXPECT_OK(env.SetContext({{{"c0", model.c0}, {"c1", model.c1}}}));
  absl::StatusOr<envs::TimeStep> ts = env.Reset(seed);
  EXPECT_OK(ts.status());
  EXPECT_OK(controller.Reset(ts->observation, envs::Ode::kMaxEpisodeSteps));
  double episode_return = 0.0;
  while (!ts->last()) {
    ts = env.Step(controller.Act(ts->observation));
    EXPECT_OK(ts.status());
    episode_return += ts->reward;
    if (xs != nullptr) xs->push_back(ts->observation[0]);
  }
  return episode_return;
}

TEST(OdeOracleTest, EveryStepIsTheReachablePointNearestZero) {
  for (const OdeModel& model : kModels) {
    for (uint64_t seed = 0; seed < 4; ++seed) {
      envs::Ode env;
      ASSERT_OK(env.SetContext({{{"c0", model.c0}, {"c1", model.c1}}}));
      ASSERT_OK_AND_ASSIGN(const envs::TimeStep start, env.Reset(seed));
      const double x0 = start.observation[0];
      // towards 0 at the fastest rate with the right sign, never past it
      const double speed = x0 > 0 ? -model.MinRate() : model.MaxRate();
      OdeOracle oracle(model);
      std::vector<double> xs;
      Episode(model, seed, oracle, &xs);
      for (size_t t = 0; t < xs.size(); ++t) {
        const double nearest =
            std::max(0.0, std::abs(x0) - static_cast<double>(t + 1) * envs::Ode::kDt * speed);
        ASSERT_NEAR(std::abs(xs[t]), nearest, 1e-12)
            << "c0 " << model.c0 << " c1 " << model.c1 << " seed " << seed << " step " << t + 1;
      }
    }
  }
}

TEST(OdeOracleTest, BeatsZeroActionAndTheProportionalLawThatIgnoresC1) {
  int strictly_better_than_proportional = 0;
  for (const OdeModel& model : kModels) {
    if (model.MinRate() == 0.0 && model.MaxRate() == 0.0) continue;  // c0 = c1 = 0: no control
    for (uint64_t seed = 0; seed < 4; ++seed) {
      OdeOracle oracle(model);
      ZeroController zero(2);
      OdeProportionalController proportional(model, 1.0 / envs::Ode::kDt);
      const double oracle_return = Episode(model, seed, oracle);
      const double zero_return = Episode(model, seed, zero);
      const double proportional_return = Episode(model, seed, proportional);
      SCOPED_TRACE(::testing::Message()
                   << "c0 " << model.c0 << " c1 " << model.c1 << " seed " << seed);
      EXPECT_GT(oracle_return, zero_return);
      EXPECT_GE(oracle_return, proportional_return);
      strictly_better_than_proportional += oracle_return > proportional_return;
      // the goal bucket from the step it can be reached on: at most ~1 / (dt |rate|) + 1 misses
      EXPECT_GT(oracle_return, 100.0);
    }
  }
  EXPECT_GT(strictly_better_than_proportional, 4);  // c1 != 0 matters
}

TEST(OdeOracleTest, ModelReadsTheContextAndRejectsOtherEnvs) {
  ASSERT_OK_AND_ASSIGN(const OdeModel model, OdeModelFor("ode", {{{"c1", -2.5}}}));
  EXPECT_EQ(model.c0, 1.0);  // the default
  EXPECT_EQ(model.c1, -2.5);
  EXPECT_THAT(OdeModelFor("di", {}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("'di'")));
  EXPECT_THAT(OdeModelFor("ode", {{{"mass", 1.0}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("mass")));
  OdeOracle oracle(model);
  EXPECT_THAT(oracle.Reset({0.0, 1.0}, 200),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("size 2")));
}

}  // namespace
}  // namespace ctxrl::eval::oracle
