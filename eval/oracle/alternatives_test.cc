#include "eval/oracle/alternatives.h"

#include <memory>
#include <string>
#include <vector>

#include "base/status_matchers.h"
#include "envs/double_integrator.h"
#include "envs/env.h"
#include "envs/ode.h"
#include "eval/oracle/controller.h"
#include "eval/oracle/double_integrator_oracle.h"
#include "eval/oracle/ode_oracle.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::eval::oracle {
namespace {

using ::ctxrl::testing::StatusIs;

// The return of `controller` in `env` from reset `seed`, and its actions.
double Episode(envs::Env& env, uint64_t seed, Controller& controller,
               std::vector<std::vector<double>>* actions = nullptr) {
  absl::StatusOr<envs::TimeStep> ts = env.Reset(seed);
  EXPECT_OK(ts.status());
  EXPECT_OK(controller.Reset(ts->observation, env.spec().max_episode_steps));
  double episode_return = 0.0;
  while (!ts->last()) {
    const std::vector<double> a = controller.Act(ts->observation);
    if (actions != nullptr) actions->push_back(a);
    ts = env.Step(a);
    EXPECT_OK(ts.status());
    episode_return += ts->reward;
  }
  return episode_return;
}

struct DiCase {
  envs::DoubleIntegrator::Variant variant;
  envs::Context context;
};

std::vector<DiCase> DiCases() {
  using Variant = envs::DoubleIntegrator::Variant;
  return {{Variant::kFrictionless, {{{"mass", 0.5}, {"action_factor", -1.0}}}},
          {Variant::kFrictionless, {{{"mass", 1.4388}, {"action_factor", 1.0}}}},
          {Variant::kFrictionless, {{{"mass", 0.1}, {"action_factor", -1.0}}}},
          {Variant::kFriction, {{{"mass", 1.0}, {"friction", 1.0}}}},
          {Variant::kFriction, {{{"mass", 0.1325}, {"friction", 1.6325}}}},
          {Variant::kFriction, {{{"mass", 2.0}, {"friction", 2.0}}}}};
}

TEST(AlternativesTest, DoubleIntegratorOracleIsAtLeastEveryAlternative) {
  for (const DiCase& c : DiCases()) {
    envs::DoubleIntegrator env(c.variant);
    ASSERT_OK(env.SetContext(c.context));
    ASSERT_OK_AND_ASSIGN(const DoubleIntegratorModel model,
                         DoubleIntegratorModelFor(env.spec().name, c.context));
    std::vector<std::unique_ptr<Controller>> alternatives;
    alternatives.push_back(std::make_unique<ZeroController>(2));
    alternatives.push_back(std::make_unique<DoubleIntegratorBangBangController>(model));
    for (double kp : {2.0, 8.0, 32.0}) {
      for (double kd : {2.0, 8.0}) {
        alternatives.push_back(std::make_unique<DoubleIntegratorPdController>(model, kp, kd));
      }
    }
    DoubleIntegratorOracleOptions square;
    square.square_box = true;
    alternatives.push_back(std::make_unique<DoubleIntegratorOracle>(model, square));
    for (uint64_t seed = 0; seed < 3; ++seed) {
      DoubleIntegratorOracle oracle(model);
      const double oracle_return = Episode(env, seed, oracle);
      for (const std::unique_ptr<Controller>& alternative : alternatives) {
        EXPECT_GE(oracle_return, Episode(env, seed, *alternative))
            << alternative->name() << " in " << c.context.ToString() << " seed " << seed;
      }
    }
  }
}

TEST(AlternativesTest, BangBangAndTunedPdReachTheGoalButLater) {
  // sanity of the alternatives themselves: they are not strawmen
  envs::DoubleIntegrator env(envs::DoubleIntegrator::Variant::kFrictionless);
  const envs::Context context{{{"mass", 1.0}, {"action_factor", -1.0}}};
  ASSERT_OK(env.SetContext(context));
  ASSERT_OK_AND_ASSIGN(const DoubleIntegratorModel model, DoubleIntegratorModelFor("di", context));
  DoubleIntegratorBangBangController bang_bang(model);
  DoubleIntegratorPdController pd(model, 4.0, 4.0);
  DoubleIntegratorOracle oracle(model);
  const double bang_bang_return = Episode(env, 1, bang_bang);
  EXPECT_GT(bang_bang_return, 70.0);
  EXPECT_GT(Episode(env, 1, pd), 50.0);
  EXPECT_LT(bang_bang_return, Episode(env, 1, oracle));
}

TEST(AlternativesTest, PdAndBangBangAreNamedAfterTheirGains) {
  const DoubleIntegratorModel model;
  EXPECT_EQ(DoubleIntegratorPdController(model, 4.0, 2.5).name(), "di_pd(kp=4,kd=2.5)");
  EXPECT_EQ(OdeProportionalController(OdeModel{}, 100.0).name(), "ode_proportional_c0(gain=100)");
  EXPECT_EQ(DoubleIntegratorBangBangController(model).name(), "di_bang_bang_to_origin");
}

TEST(AlternativesTest, LocalSearchNeverReturnsLessThanItsStartAndCanImproveOnIt) {
  envs::DoubleIntegrator env(envs::DoubleIntegrator::Variant::kFrictionless);
  const envs::Context context{{{"mass", 0.8}, {"action_factor", 1.0}}};
  ASSERT_OK(env.SetContext(context));
  ASSERT_OK_AND_ASSIGN(const DoubleIntegratorModel model, DoubleIntegratorModelFor("di", context));
  LocalSearchOptions options;
  options.population = 60;
  options.iterations = 15;
  // from the oracle: at least its return
  DoubleIntegratorOracle oracle(model);
  std::vector<std::vector<double>> oracle_actions;
  const double oracle_return = Episode(env, 3, oracle, &oracle_actions);
  ASSERT_OK_AND_ASSIGN(const double from_oracle,
                       LocalSearchReturn(env, 3, oracle_actions, options));
  EXPECT_GE(from_oracle, oracle_return);
  // from a slow PD law it finds better sequences
  DoubleIntegratorPdController slow(model, 1.0, 2.0);
  std::vector<std::vector<double>> slow_actions;
  const double slow_return = Episode(env, 3, slow, &slow_actions);
  ASSERT_OK_AND_ASSIGN(const double from_slow, LocalSearchReturn(env, 3, slow_actions, options));
  EXPECT_GT(from_slow, slow_return);
  EXPECT_LE(from_slow, oracle_return);
  EXPECT_THAT(LocalSearchReturn(env, 3, {}, options).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, ::testing::HasSubstr("no actions")));
}

}  // namespace
}  // namespace ctxrl::eval::oracle
