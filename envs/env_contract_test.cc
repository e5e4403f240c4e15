// The dm_control-style contract every registered environment satisfies:
// spec conformance, determinism under a seed, randomised initial states, no constant
// observation elements, every context parameter changes the dynamics, fixed-length episodes
// that end truncated, clipping of finite out-of-bounds actions, and the errors for bad input.
//
// Parameterised over RegisteredNames(): an env library linked into this test joins it.
#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "base/rng.h"
#include "base/status_matchers.h"
#include "envs/context_sets.h"
#include "envs/env.h"
#include "envs/registry.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::envs {
namespace {

using ::ctxrl::testing::IsOk;
using ::ctxrl::testing::StatusIs;
using ::testing::HasSubstr;

std::vector<double> RandomAction(const EnvSpec& spec, Rng& rng) {
  std::vector<double> action(static_cast<size_t>(spec.action.dim));
  for (size_t i = 0; i < action.size(); ++i) {
    action[i] = rng.Uniform(spec.action.minimum[i], spec.action.maximum[i]);
  }
  return action;
}

// Reset(seed), then up to `max_steps` uniformly random actions drawn from `action_seed`.
// Returns every TimeStep, the first included.
std::vector<TimeStep> Rollout(Env& env, uint64_t seed, uint64_t action_seed, int max_steps) {
  std::vector<TimeStep> trajectory;
  absl::StatusOr<TimeStep> ts = env.Reset(seed);
  EXPECT_THAT(ts, IsOk());
  if (!ts.ok()) return trajectory;
  trajectory.push_back(*ts);
  Rng rng(action_seed);
  for (int t = 0; t < max_steps && !ts->last(); ++t) {
    ts = env.Step(RandomAction(env.spec(), rng));
    EXPECT_THAT(ts, IsOk()) << "step " << t;
    if (!ts.ok()) break;
    trajectory.push_back(*ts);
  }
  return trajectory;
}

void ExpectSameTrajectory(const std::vector<TimeStep>& a, const std::vector<TimeStep>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t t = 0; t < a.size(); ++t) {
    EXPECT_EQ(a[t].type, b[t].type) << "t=" << t;
    EXPECT_EQ(a[t].observation, b[t].observation) << "t=" << t;
    EXPECT_EQ(a[t].reward, b[t].reward) << "t=" << t;
    EXPECT_EQ(a[t].discount, b[t].discount) << "t=" << t;
  }
}

bool TrajectoriesDiffer(const std::vector<TimeStep>& a, const std::vector<TimeStep>& b) {
  if (a.size() != b.size()) return true;
  for (size_t t = 0; t < a.size(); ++t) {
    if (a[t].observation != b[t].observation) return true;
  }
  return false;
}

// Two admissible values of `parameter` that should give different dynamics: the env's
// training range ends (or its listed values) when it has context sets, else the default and a
// value next to it.
std::vector<double> TwoValues(const std::string& env, const ContextParameter& parameter) {
  if (absl::StatusOr<std::vector<ContextRange>> ranges = ContextRanges(env); ranges.ok()) {
    for (const ContextRange& range : *ranges) {
      if (range.name != parameter.name) continue;
      if (!range.listed_values.empty())
        return {range.listed_values.front(), range.listed_values.back()};
      return {range.train_min, range.train_max};
    }
  }
  if (!parameter.allowed_values.empty()) {
    return {parameter.allowed_values.front(), parameter.allowed_values.back()};
  }
  const double d = parameter.default_value;
  const double other = d + 0.5 * (std::abs(d) > 0 ? std::abs(d) : 1.0);
  return {d, other <= parameter.max_value ? other : d - 0.5 * std::abs(d)};
}

// Values outside the parameter's domain (always NaN, plus finite ones where the domain has a
// finite end or a list).
std::vector<double> OutOfDomainValues(const ContextParameter& p) {
  std::vector<double> values = {std::nan("")};
  if (!p.allowed_values.empty()) {
    values.push_back(0.5 * (p.allowed_values.front() + p.allowed_values.back()) + 0.123);
    return values;
  }
  if (std::isfinite(p.min_value)) values.push_back(p.min_exclusive ? p.min_value : p.min_value - 1);
  if (std::isfinite(p.max_value)) values.push_back(p.max_value + 1);
  return values;
}

class EnvContractTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    absl::StatusOr<std::unique_ptr<Env>> env = MakeEnv(GetParam());
    ASSERT_THAT(env, IsOk());
    env_ = *std::move(env);
  }

  std::unique_ptr<Env> Fresh() {
    absl::StatusOr<std::unique_ptr<Env>> env = MakeEnv(GetParam());
    EXPECT_THAT(env, IsOk());
    return env.ok() ? *std::move(env) : nullptr;
  }

  const EnvSpec& spec() const { return env_->spec(); }

  std::unique_ptr<Env> env_;
};

TEST_P(EnvContractTest, SpecIsWellFormed) {
  EXPECT_EQ(spec().name, GetParam());
  EXPECT_GT(spec().observation.dim, 0);
  EXPECT_EQ(spec().observation.minimum.size(), static_cast<size_t>(spec().observation.dim));
  EXPECT_EQ(spec().observation.maximum.size(), static_cast<size_t>(spec().observation.dim));
  for (int i = 0; i < spec().observation.dim; ++i) {
    EXPECT_LE(spec().observation.minimum[i], spec().observation.maximum[i]) << i;
  }
  EXPECT_GT(spec().action.dim, 0);
  ASSERT_EQ(spec().action.minimum.size(), static_cast<size_t>(spec().action.dim));
  ASSERT_EQ(spec().action.maximum.size(), static_cast<size_t>(spec().action.dim));
  for (int i = 0; i < spec().action.dim; ++i) {
    EXPECT_TRUE(std::isfinite(spec().action.minimum[i]) && std::isfinite(spec().action.maximum[i]));
    EXPECT_LT(spec().action.minimum[i], spec().action.maximum[i]) << i;
  }
  EXPECT_GT(spec().max_episode_steps, 0);
  EXPECT_FALSE(spec().context_parameters.empty());
  std::set<std::string> names;
  for (const ContextParameter& p : spec().context_parameters) {
    EXPECT_TRUE(names.insert(p.name).second) << "duplicate parameter " << p.name;
  }
  // a fresh env holds its completed default context
  ASSERT_OK_AND_ASSIGN(Context defaults, CompleteContext(spec(), Context{}));
  EXPECT_EQ(env_->context().ToString(), defaults.ToString());
}

TEST_P(EnvContractTest, ObservationsAndRewardsConformToTheSpec) {
  for (uint64_t seed : {0u, 1u}) {
    const std::vector<TimeStep> trajectory =
        Rollout(*env_, seed, 100 + seed, spec().max_episode_steps);
    ASSERT_FALSE(trajectory.empty());
    EXPECT_EQ(trajectory.front().type, StepType::kFirst);
    for (size_t t = 0; t < trajectory.size(); ++t) {
      const TimeStep& ts = trajectory[t];
      ASSERT_EQ(ts.observation.size(), static_cast<size_t>(spec().observation.dim)) << "t=" << t;
      for (size_t i = 0; i < ts.observation.size(); ++i) {
        ASSERT_TRUE(std::isfinite(ts.observation[i])) << "t=" << t << " i=" << i;
        EXPECT_GE(ts.observation[i], spec().observation.minimum[i]) << "t=" << t << " i=" << i;
        EXPECT_LE(ts.observation[i], spec().observation.maximum[i]) << "t=" << t << " i=" << i;
      }
      EXPECT_TRUE(std::isfinite(ts.reward)) << "t=" << t;
      EXPECT_TRUE(ts.discount == 0.0 || ts.discount == 1.0) << "t=" << t;
      if (t > 0 && t + 1 < trajectory.size()) {
        EXPECT_EQ(ts.type, StepType::kMid) << "t=" << t;
      }
    }
  }
}

TEST_P(EnvContractTest, SameSeedGivesTheSameTrajectory) {
  std::unique_ptr<Env> other = Fresh();
  ASSERT_NE(other, nullptr);
  const std::vector<TimeStep> a = Rollout(*env_, 7, 8, spec().max_episode_steps);
  const std::vector<TimeStep> b = Rollout(*other, 7, 8, spec().max_episode_steps);
  ExpectSameTrajectory(a, b);
  // and Reset fully restores the state, also in the middle of an episode
  Rollout(*env_, 3, 4, spec().max_episode_steps / 2);
  ExpectSameTrajectory(Rollout(*env_, 7, 8, spec().max_episode_steps), a);
}

TEST_P(EnvContractTest, DifferentSeedsGiveDifferentInitialStates) {
  std::vector<std::vector<double>> initial;
  for (uint64_t seed = 0; seed < 6; ++seed) {
    ASSERT_OK_AND_ASSIGN(TimeStep ts, env_->Reset(seed));
    for (const std::vector<double>& previous : initial) {
      EXPECT_NE(ts.observation, previous) << "seed " << seed;
    }
    initial.push_back(ts.observation);
  }
}

TEST_P(EnvContractTest, NoObservationElementIsConstant) {
  std::vector<std::set<double>> seen(static_cast<size_t>(spec().observation.dim));
  for (uint64_t seed = 0; seed < 3; ++seed) {
    for (const TimeStep& ts : Rollout(*env_, seed, seed + 50, spec().max_episode_steps)) {
      for (size_t i = 0; i < seen.size() && i < ts.observation.size(); ++i) {
        seen[i].insert(ts.observation[i]);
      }
    }
  }
  for (size_t i = 0; i < seen.size(); ++i) EXPECT_GT(seen[i].size(), 1u) << "element " << i;
}

TEST_P(EnvContractTest, EachContextParameterChangesTheDynamics) {
  for (const ContextParameter& parameter : spec().context_parameters) {
    const std::vector<double> values = TwoValues(GetParam(), parameter);
    std::vector<std::vector<TimeStep>> trajectories;
    for (double value : values) {
      ASSERT_OK(env_->SetContext(Context{{{parameter.name, value}}}));
      trajectories.push_back(Rollout(*env_, 11, 12, spec().max_episode_steps));
    }
    EXPECT_TRUE(TrajectoriesDiffer(trajectories[0], trajectories[1]))
        << parameter.name << " = " << values[0] << " vs " << values[1];
  }
}

TEST_P(EnvContractTest, EpisodesEndTruncatedAtTheTimeLimit) {
  const std::vector<TimeStep> trajectory = Rollout(*env_, 5, 6, spec().max_episode_steps + 10);
  // one first step plus max_episode_steps steps: none of our envs terminates
  ASSERT_EQ(trajectory.size(), static_cast<size_t>(spec().max_episode_steps) + 1);
  for (size_t t = 0; t + 1 < trajectory.size(); ++t) {
    EXPECT_FALSE(trajectory[t].last()) << "t=" << t;
    EXPECT_FALSE(trajectory[t].terminated) << "t=" << t;
    EXPECT_FALSE(trajectory[t].truncated) << "t=" << t;
    EXPECT_EQ(trajectory[t].discount, 1.0) << "t=" << t;
  }
  const TimeStep& last = trajectory.back();
  EXPECT_EQ(last.type, StepType::kLast);
  EXPECT_TRUE(last.truncated);
  EXPECT_FALSE(last.terminated);
  EXPECT_EQ(last.discount, 1.0);  // learners bootstrap through truncation
  Rng rng(0);
  EXPECT_THAT(env_->Step(RandomAction(spec(), rng)),
              StatusIs(absl::StatusCode::kFailedPrecondition, ::testing::_));
}

TEST_P(EnvContractTest, FiniteOutOfBoundsActionsAreClipped) {
  std::unique_ptr<Env> other = Fresh();
  ASSERT_NE(other, nullptr);
  ASSERT_OK(env_->Reset(9).status());
  ASSERT_OK(other->Reset(9).status());
  Rng rng(10);
  const BoundedSpec& bounds = spec().action;
  for (int t = 0; t < std::min(50, spec().max_episode_steps); ++t) {
    std::vector<double> outside(static_cast<size_t>(bounds.dim)), at_bound(outside.size());
    for (size_t i = 0; i < outside.size(); ++i) {
      const bool high = rng.Bernoulli(0.5);
      const double width = bounds.maximum[i] - bounds.minimum[i];
      outside[i] = high ? bounds.maximum[i] + 3 * width : bounds.minimum[i] - 3 * width;
      at_bound[i] = high ? bounds.maximum[i] : bounds.minimum[i];
    }
    ASSERT_OK_AND_ASSIGN(TimeStep a, env_->Step(outside));
    ASSERT_OK_AND_ASSIGN(TimeStep b, other->Step(at_bound));
    ASSERT_EQ(a.observation, b.observation) << "t=" << t;
    ASSERT_EQ(a.reward, b.reward) << "t=" << t;
  }
}

TEST_P(EnvContractTest, RejectsUnknownAndOutOfDomainContexts) {
  const std::string before = env_->context().ToString();
  EXPECT_THAT(env_->SetContext(Context{{{"no_such_parameter", 1.0}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("no_such_parameter")));
  for (const ContextParameter& p : spec().context_parameters) {
    for (double value : OutOfDomainValues(p)) {
      EXPECT_THAT(env_->SetContext(Context{{{p.name, value}}}),
                  StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(p.name)))
          << p.name << " = " << value;
    }
  }
  EXPECT_EQ(env_->context().ToString(), before) << "a rejected context must not be applied";
}

TEST_P(EnvContractTest, RejectsBadActionsAndStepBeforeReset) {
  std::vector<double> action(static_cast<size_t>(spec().action.dim), 0.0);
  EXPECT_THAT(env_->Step(action), StatusIs(absl::StatusCode::kFailedPrecondition, ::testing::_));
  ASSERT_OK(env_->Reset(0).status());
  std::vector<double> nan_action = action;
  nan_action.back() = std::nan("");
  EXPECT_THAT(env_->Step(nan_action), StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
  std::vector<double> inf_action = action;
  inf_action.front() = -INFINITY;
  EXPECT_THAT(env_->Step(inf_action), StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
  std::vector<double> too_long = action;
  too_long.push_back(0.0);
  EXPECT_THAT(env_->Step(too_long), StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
  EXPECT_THAT(env_->Step(std::vector<double>{}),
              StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
  // a rejected action does not advance or break the episode
  EXPECT_OK(env_->Step(action).status());
}

TEST_P(EnvContractTest, AcceptsEveryInstanceOfItsContextSets) {
  if (!ContextRanges(GetParam()).ok()) GTEST_SKIP() << "no context sets for " << GetParam();
  for (ContextSetKind kind : kAllContextSetKinds) {
    ASSERT_OK_AND_ASSIGN(std::vector<Context> set, MakeContextSet(GetParam(), kind));
    for (const Context& context : set) {
      ASSERT_OK(env_->SetContext(context)) << ContextSetKindName(kind) << " " << context.ToString();
      // the sets name the parameters in the spec's (Table 1) order
      EXPECT_EQ(env_->context().ToString(), context.ToString());
      ASSERT_OK(env_->Reset(0).status());
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllRegistered, EnvContractTest, ::testing::ValuesIn(RegisteredNames()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           return param_info.param;
                         });

}  // namespace
}  // namespace ctxrl::envs
