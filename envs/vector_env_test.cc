#include "envs/vector_env.h"

#include <cmath>
#include <memory>
#include <set>
#include <vector>

#include "base/rng.h"
#include "base/status_matchers.h"
#include "envs/context_sets.h"
#include "envs/env.h"
#include "envs/fake_env.h"
#include "envs/registry.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::envs {
namespace {

using ::ctxrl::testing::IsOk;
using ::ctxrl::testing::StatusIs;
using ::testing::AllOf;
using ::testing::HasSubstr;

// instance k of this env terminates at step 3 when k is even and never when k is odd, so a
// VectorEnv of two of them goes out of step
CTXRL_REGISTER_ENV("vector_env_test_uneven", []() -> absl::StatusOr<std::unique_ptr<Env>> {
  static int made = 0;
  FakeEnvOptions options;
  options.name = "vector_env_test_uneven";
  options.terminate_at_step = (made++ % 2 == 0) ? 3 : -1;
  return std::make_unique<FakeEnv>(options);
});

CTXRL_REGISTER_ENV("vector_env_test_fake", []() -> absl::StatusOr<std::unique_ptr<Env>> {
  FakeEnvOptions options;
  options.name = "vector_env_test_fake";
  return std::make_unique<FakeEnv>(options);
});

std::vector<double> RandomActions(const VectorEnv& envs, Rng& rng) {
  std::vector<double> actions(static_cast<size_t>(envs.num_envs() * envs.spec().action.dim));
  for (double& a : actions) a = rng.Uniform(-1.0, 1.0);
  return actions;
}

TEST(VectorEnvTest, HoldsOneInstancePerContextOfTheSet) {
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<VectorEnv> envs,
                       VectorEnv::CreateForContextSet("di", ContextSetKind::kEvalOut, 3));
  ASSERT_OK_AND_ASSIGN(std::vector<Context> set, MakeContextSet("di", ContextSetKind::kEvalOut));
  ASSERT_EQ(envs->num_envs(), 20);
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(envs->contexts()[static_cast<size_t>(i)].ToString(),
              set[static_cast<size_t>(i)].ToString());
    EXPECT_EQ(envs->env(i).context().ToString(), set[static_cast<size_t>(i)].ToString());
  }
}

TEST(VectorEnvTest, ContextMatrixHoldsTheRawCompletedContexts) {
  std::vector<Context> contexts = {Context{{{"action_factor", -1.0}}},
                                   Context{{{"action_factor", 1.0}, {"mass", 0.25}}}};
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<VectorEnv> envs, VectorEnv::Create("di", contexts, 0, 0));
  // [2 envs, (mass, action_factor)], defaults filled in
  EXPECT_THAT(envs->ContextMatrix(), ::testing::ElementsAre(1.0, -1.0, 0.25, 1.0));
}

TEST(VectorEnvTest, EachRowIsASingleEnvUnderItsContextAndDerivedSeed) {
  const uint64_t run_seed = 42;
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<VectorEnv> envs,
                       VectorEnv::CreateForContextSet("ode", ContextSetKind::kTrain, run_seed));
  ASSERT_OK_AND_ASSIGN(std::vector<Context> set, MakeContextSet("ode", ContextSetKind::kTrain));
  std::vector<std::unique_ptr<Env>> singles;
  for (int i = 0; i < 20; ++i) {
    ASSERT_OK_AND_ASSIGN(std::unique_ptr<Env> env, MakeEnv("ode"));
    ASSERT_OK(env->SetContext(set[static_cast<size_t>(i)]));
    singles.push_back(std::move(env));
  }
  Rng rng(1);
  for (int episode = 0; episode < 2; ++episode) {
    ASSERT_OK(envs->Reset());
    std::vector<TimeStep> expected(20);
    for (int i = 0; i < 20; ++i) {
      ASSERT_OK_AND_ASSIGN(
          expected[static_cast<size_t>(i)],
          singles[static_cast<size_t>(i)]->Reset(
              EpisodeSeed(run_seed, static_cast<uint64_t>(ContextSetKind::kTrain), i, episode)));
    }
    while (true) {
      const VectorTimeStep& ts = envs->timestep();
      for (int i = 0; i < 20; ++i) {
        const TimeStep& e = expected[static_cast<size_t>(i)];
        ASSERT_EQ(std::vector<double>(ts.observation(i).begin(), ts.observation(i).end()),
                  e.observation);
        ASSERT_EQ(ts.rewards[static_cast<size_t>(i)], e.reward);
        ASSERT_EQ(ts.type, e.type);
        ASSERT_EQ(ts.truncated[static_cast<size_t>(i)] != 0, e.truncated);
      }
      if (ts.last()) break;
      const std::vector<double> actions = RandomActions(*envs, rng);
      ASSERT_OK(envs->Step(actions));
      for (int i = 0; i < 20; ++i) {
        ASSERT_OK_AND_ASSIGN(
            expected[static_cast<size_t>(i)],
            singles[static_cast<size_t>(i)]->Step(
                absl::MakeConstSpan(actions).subspan(static_cast<size_t>(2 * i), 2)));
      }
    }
  }
  EXPECT_EQ(envs->episodes_started(), 2);
}

TEST(VectorEnvTest, SeedsDifferAcrossRunsSetsInstancesAndEpisodes) {
  std::set<uint64_t> seeds;
  int count = 0;
  for (uint64_t run = 0; run < 3; ++run) {
    for (uint64_t set = 0; set < 3; ++set) {
      for (int index = 0; index < 20; ++index) {
        for (int64_t episode = 0; episode < 5; ++episode) {
          seeds.insert(EpisodeSeed(run, set, index, episode));
          ++count;
        }
      }
    }
  }
  EXPECT_EQ(seeds.size(), static_cast<size_t>(count));
  // so instances under the same context start differently, and so do successive episodes
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<VectorEnv> envs,
                       VectorEnv::Create("di", std::vector<Context>(3), 0, 0));
  ASSERT_OK(envs->Reset());
  const std::vector<double> first = envs->timestep().observations;
  EXPECT_NE(envs->timestep().observation(0)[0], envs->timestep().observation(1)[0]);
  EXPECT_NE(envs->timestep().observation(1)[0], envs->timestep().observation(2)[0]);
  ASSERT_OK(envs->Reset());
  EXPECT_NE(envs->timestep().observations, first);
}

TEST(VectorEnvTest, ThreadCountDoesNotChangeTheResults) {
  std::vector<std::vector<double>> results;
  for (int threads : {1, 2, 3}) {
    ASSERT_OK_AND_ASSIGN(std::unique_ptr<VectorEnv> envs,
                         VectorEnv::CreateForContextSet("di_friction", ContextSetKind::kTrain, 5,
                                                        VectorEnvOptions{threads}));
    Rng rng(2);
    std::vector<double> trace;
    ASSERT_OK(envs->Reset());
    while (!envs->timestep().last()) {
      ASSERT_OK(envs->Step(RandomActions(*envs, rng)));
      trace.insert(trace.end(), envs->timestep().observations.begin(),
                   envs->timestep().observations.end());
      trace.insert(trace.end(), envs->timestep().rewards.begin(), envs->timestep().rewards.end());
    }
    results.push_back(trace);
  }
  EXPECT_EQ(results[0], results[1]);
  EXPECT_EQ(results[0], results[2]);
}

TEST(VectorEnvTest, EpisodesEndTogetherTruncatedThenNeedAReset) {
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<VectorEnv> envs,
                       VectorEnv::CreateForContextSet("di", ContextSetKind::kTrain, 0));
  const std::vector<double> zeros(40, 0.0);
  EXPECT_THAT(envs->Step(zeros),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("Reset")));
  ASSERT_OK(envs->Reset());
  EXPECT_EQ(envs->timestep().type, StepType::kFirst);
  for (int t = 1; t <= 100; ++t) {
    ASSERT_OK(envs->Step(zeros));
    const VectorTimeStep& ts = envs->timestep();
    EXPECT_EQ(ts.last(), t == 100);
    for (int i = 0; i < 20; ++i) {
      EXPECT_EQ(ts.truncated[static_cast<size_t>(i)], t == 100 ? 1 : 0);
      EXPECT_EQ(ts.terminated[static_cast<size_t>(i)], 0);
      EXPECT_EQ(ts.discounts[static_cast<size_t>(i)], 1.0);
    }
  }
  EXPECT_THAT(envs->Step(zeros), StatusIs(absl::StatusCode::kFailedPrecondition, ::testing::_));
  EXPECT_OK(envs->Reset());
  EXPECT_OK(envs->Step(zeros));
}

TEST(VectorEnvTest, WrongActionSizeStepsNothing) {
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<VectorEnv> envs,
                       VectorEnv::Create("vector_env_test_fake", std::vector<Context>(4), 0, 0));
  ASSERT_OK(envs->Reset());
  EXPECT_THAT(envs->Step(std::vector<double>(7, 0.0)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("expected 4 x 2 = 8")));
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(dynamic_cast<const FakeEnv&>(envs->env(i)).total_steps(), 0);
  }
  EXPECT_OK(envs->Step(std::vector<double>(8, 0.0)));  // still running
}

TEST(VectorEnvTest, AnInstanceErrorNamesTheInstanceAndStopsTheEpisode) {
  ASSERT_OK_AND_ASSIGN(
      std::unique_ptr<VectorEnv> envs,
      VectorEnv::CreateForContextSet("di", ContextSetKind::kTrain, 0, VectorEnvOptions{2}));
  ASSERT_OK(envs->Reset());
  std::vector<double> actions(40, 0.0);
  actions[2 * 13 + 1] = std::nan("");
  EXPECT_THAT(envs->Step(actions),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       AllOf(HasSubstr("instance 13"), HasSubstr("mass=1.1735,action_factor=1"),
                             HasSubstr("action[1]"))));
  actions[2 * 13 + 1] = 0.0;
  EXPECT_THAT(envs->Step(actions), StatusIs(absl::StatusCode::kFailedPrecondition, ::testing::_));
  EXPECT_OK(envs->Reset());
  EXPECT_OK(envs->Step(actions));
}

TEST(VectorEnvTest, EpisodesOutOfStepAreInternal) {
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<VectorEnv> envs,
                       VectorEnv::Create("vector_env_test_uneven", std::vector<Context>(2), 0, 0));
  ASSERT_OK(envs->Reset());
  const std::vector<double> actions(4, 0.1);
  ASSERT_OK(envs->Step(actions));
  ASSERT_OK(envs->Step(actions));
  EXPECT_THAT(envs->Step(actions),
              StatusIs(absl::StatusCode::kInternal, HasSubstr("fixed-length episodes")));
}

TEST(VectorEnvTest, ResetWithSeedsUsesTheGivenSeeds) {
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<VectorEnv> envs,
                       VectorEnv::Create("vector_env_test_fake", std::vector<Context>(3), 0, 0));
  EXPECT_THAT(envs->ResetWithSeeds(std::vector<uint64_t>{1, 2}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("2 seeds for 3")));
  ASSERT_OK(envs->ResetWithSeeds(std::vector<uint64_t>{7, 8, 9}));
  for (int i = 0; i < 3; ++i) {
    EXPECT_THAT(dynamic_cast<const FakeEnv&>(envs->env(i)).reset_seeds(),
                ::testing::ElementsAre(static_cast<uint64_t>(7 + i)));
  }
  EXPECT_EQ(envs->episodes_started(), 0);
}

TEST(VectorEnvTest, CreateReportsBadArguments) {
  EXPECT_THAT(VectorEnv::Create("dii", std::vector<Context>(2), 0, 0),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("dii")));
  EXPECT_THAT(VectorEnv::Create("di", {}, 0, 0),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("at least one")));
  EXPECT_THAT(VectorEnv::Create("di", std::vector<Context>(2), 0, 0, VectorEnvOptions{0}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("num_threads")));
  std::vector<Context> contexts(3);
  contexts[2] = Context{{{"mass", -1.0}}};
  EXPECT_THAT(VectorEnv::Create("di", contexts, 0, 0),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       AllOf(HasSubstr("instance 2"), HasSubstr("mass=-1"))));
  EXPECT_THAT(VectorEnv::CreateForContextSet("di", ContextSetKind::kTrain, 0, {}, 0),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("num_instances")));
}

// Steps `env` `steps` times with uniformly random actions from `rng` (resetting after a last
// step); returns every observation and reward seen, for bitwise comparison.
std::vector<double> RandomSteps(VectorEnv& env, int steps, Rng& rng) {
  std::vector<double> seen;
  const BoundedSpec& bounds = env.spec().action;
  std::vector<double> actions(static_cast<size_t>(env.num_envs() * bounds.dim));
  for (int t = 0; t < steps; ++t) {
    if (env.timestep().last()) {
      EXPECT_OK(env.Reset());
    }
    for (size_t k = 0; k < actions.size(); ++k) {
      const size_t j = k % static_cast<size_t>(bounds.dim);
      actions[k] = rng.Uniform(bounds.minimum[j], bounds.maximum[j]);
    }
    EXPECT_OK(env.Step(actions));
    const VectorTimeStep& ts = env.timestep();
    seen.insert(seen.end(), ts.observations.begin(), ts.observations.end());
    seen.insert(seen.end(), ts.rewards.begin(), ts.rewards.end());
  }
  return seen;
}

class VectorEnvRestoreTest : public ::testing::TestWithParam<std::string> {};

// Mid-episode, in the second episode: a restored env continues bit for bit, for every env
// (the MuJoCo ones included, whose simulators keep more state than the observation shows).
TEST_P(VectorEnvRestoreTest, ARestoredEnvContinuesBitForBit) {
  ASSERT_OK_AND_ASSIGN(
      std::unique_ptr<VectorEnv> original,
      VectorEnv::CreateForContextSet(GetParam(), ContextSetKind::kTrain, 7, {}, 3));
  ASSERT_OK_AND_ASSIGN(
      std::unique_ptr<VectorEnv> restored,
      VectorEnv::CreateForContextSet(GetParam(), ContextSetKind::kTrain, 7, {}, 3));
  ASSERT_OK(original->Reset());
  Rng rng(3);
  RandomSteps(*original, original->spec().max_episode_steps + 13, rng);
  ASSERT_OK(restored->Restore(original->State()));
  EXPECT_EQ(restored->episodes_started(), original->episodes_started());
  EXPECT_EQ(restored->timestep().observations, original->timestep().observations);
  Rng rng_a(4), rng_b(4);
  EXPECT_EQ(RandomSteps(*restored, 40, rng_b), RandomSteps(*original, 40, rng_a));
}

INSTANTIATE_TEST_SUITE_P(AllEnvs, VectorEnvRestoreTest,
                         ::testing::Values("di", "di_friction", "ode", "cartpole", "ball_in_cup",
                                           "walker", "reacher_easy", "reacher_hard", "cheetah_run",
                                           "walker2d", "hopper"));

TEST(VectorEnvTest, RestoreRefusesAStateOfAnotherShape) {
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<VectorEnv> env,
                       VectorEnv::CreateForContextSet("di", ContextSetKind::kTrain, 7, {}, 3));
  VectorEnvState state;
  state.reset = true;
  state.reset_seeds = {1, 2};
  EXPECT_THAT(env->Restore(state),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("3 instances")));
  // a fresh env's state restores to a fresh env
  ASSERT_OK(env->Restore(VectorEnvState()));
  EXPECT_EQ(env->episodes_started(), 0);
}

}  // namespace
}  // namespace ctxrl::envs
