// What hopper and walker2d share (planar_runner.h), on each of them: the registered spec, the
// reward, the observation, the initial state, no termination, the contexts and determinism. Each
// model's own numbers and healthy test: hopper_test.cc, walker2d_test.cc.
#include "envs/mujoco/planar_runner.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "base/rng.h"
#include "base/status_matchers.h"
#include "envs/env.h"
#include "envs/mujoco/hopper.h"
#include "envs/mujoco/model.h"
#include "envs/mujoco/planar_runner_testing.h"
#include "envs/mujoco/walker2d.h"
#include "envs/registry.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::envs::mujoco {
namespace {

using ::ctxrl::testing::IsOk;
using ::ctxrl::testing::StatusIs;
using ::testing::_;
using ::testing::HasSubstr;

// One step from a state held in the air with zero control: where the body is and what it earns.
struct FreeFlight {
  double height, angle, speed, reward;
};

struct Runner {
  PlanarRunnerBody (*body)();
  const char* runfile;
  double gear;  // every motor's, N m at actuator strength 1
  // rewards of one step (speed, plus 1 while healthy: the cases cross the body's healthy test)
  std::vector<FreeFlight> flights;
  // the control cost of {0.5, -0.5, 1.0, 0.3, 0, 0} (the first num_hinges of it), and of the
  // same with its first element at 1 (the bound)
  double control_cost, control_cost_at_bound;
};

std::string RunnerName(const ::testing::TestParamInfo<Runner>& info) {
  return info.param.body().name;
}

class PlanarRunnerTest : public ::testing::TestWithParam<Runner> {
 protected:
  std::unique_ptr<PlanarRunnerEnv> MakeEnv() const {
    return MakeRunnerOrDie(GetParam().body(), GetParam().runfile);
  }
  int hinges() const { return GetParam().body().num_hinges; }
  std::vector<double> ZeroAction() const { return std::vector<double>(hinges(), 0.0); }
  // {0.5, -0.5, 1.0, 0.3, 0, 0} cut to the action's size, with its first element `first`
  std::vector<double> Action(double first) const {
    std::vector<double> action = {first, -0.5, 1.0, 0.3, 0.0, 0.0};
    action.resize(hinges());
    return action;
  }
};

TEST_P(PlanarRunnerTest, IsRegisteredWithItsSpec) {
  const std::string name = GetParam().body().name;
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Env> env, ::ctxrl::envs::MakeEnv(name));
  const EnvSpec& spec = env->spec();
  const int positions = hinges() + 2, velocities = hinges() + 3;
  EXPECT_EQ(spec.name, name);
  EXPECT_EQ(spec.observation.dim, positions + velocities);
  for (int i = 0; i < positions; ++i) EXPECT_EQ(spec.observation.maximum[i], INFINITY) << i;
  for (int i = positions; i < positions + velocities; ++i) {
    EXPECT_EQ(spec.observation.minimum[i], -10.0) << i;
    EXPECT_EQ(spec.observation.maximum[i], 10.0) << i;
  }
  EXPECT_EQ(spec.action.dim, hinges());
  EXPECT_EQ(spec.max_episode_steps, 1000);
  ASSERT_EQ(spec.context_parameters.size(), 2u);
  EXPECT_EQ(spec.context_parameters[0].name, "gravity");
  EXPECT_EQ(spec.context_parameters[0].default_value, 9.81);
  EXPECT_EQ(spec.context_parameters[1].name, "actuator_strength");
  EXPECT_EQ(spec.context_parameters[1].default_value, 1.0);
}

// The physics every runner's MJCF sets: RK4 at 0.002 s, 4 steps per control step, the torso
// 1.25 m up in the reference pose, free root joints.
TEST_P(PlanarRunnerTest, SharedPhysicsOfTheModel) {
  auto env = MakeEnv();
  const mjModel& m = env->context_model();
  EXPECT_DOUBLE_EQ(m.opt.timestep, 0.002);
  EXPECT_EQ(m.opt.integrator, mjINT_RK4);
  EXPECT_EQ(env->substeps(), 4);
  EXPECT_DOUBLE_EQ(m.opt.gravity[2], -9.81);
  EXPECT_EQ(m.qpos0[1], 1.25);  // rootz's reference: qpos[1] is the torso's height
  for (int j = 0; j < 3; ++j) {
    EXPECT_FALSE(m.jnt_limited[j]) << j;
    EXPECT_EQ(m.dof_damping[j], 0.0) << j;
  }
  for (int i = 0; i < hinges(); ++i) {
    EXPECT_EQ(m.actuator_gear[6 * i], GetParam().gear) << i;
    EXPECT_EQ(m.actuator_ctrlrange[2 * i], -1.0) << i;
    EXPECT_EQ(m.actuator_ctrlrange[2 * i + 1], 1.0) << i;
  }
}

// reward = (x after - x before) / 0.008 + healthy - 1e-3 sum(a^2). In the air, translating at
// `speed` with every joint at 0 and no control, nothing but gravity acts (straight down), so the
// torso advances exactly speed * 0.008: the reward is speed + 1 when healthy, speed when not.
TEST_P(PlanarRunnerTest, RewardIsForwardSpeedPlusHealthyMinusControlCost) {
  auto env = MakeEnv();
  ASSERT_THAT(env->Reset(0), IsOk());
  for (const FreeFlight& c : GetParam().flights) {
    SCOPED_TRACE(::testing::Message()
                 << "height " << c.height << " angle " << c.angle << " speed " << c.speed);
    PlaceInTheAir(*env, c.height, c.angle, c.speed);
    ASSERT_OK_AND_ASSIGN(TimeStep t, env->Step(ZeroAction()));
    EXPECT_NEAR(env->data().qpos[0], c.speed * 0.008, 1e-12);
    EXPECT_NEAR(t.reward, c.reward, 1e-9);
  }
  PlaceInTheAir(*env, 1.5, 0.0, 2.0);
  ASSERT_OK_AND_ASSIGN(TimeStep t, env->Step(Action(0.5)));
  const double forward = env->data().qpos[0] / 0.008;
  EXPECT_NEAR(t.reward, forward + 1.0 - GetParam().control_cost, 1e-12);
  // an action outside the bounds is clipped first, and the cost is that of the clipped action
  PlaceInTheAir(*env, 1.5, 0.0, 2.0);
  ASSERT_OK_AND_ASSIGN(TimeStep at_bound, env->Step(Action(1.0)));
  PlaceInTheAir(*env, 1.5, 0.0, 2.0);
  ASSERT_OK_AND_ASSIGN(TimeStep clipped, env->Step(Action(3.0)));
  EXPECT_EQ(clipped.reward, at_bound.reward);
  EXPECT_NEAR(clipped.reward,
              env->data().qpos[0] / 0.008 + 1.0 - GetParam().control_cost_at_bound, 1e-12);
}

TEST_P(PlanarRunnerTest, ObservationIsPositionWithoutRootxThenClippedVelocity) {
  auto env = MakeEnv();
  const int positions = hinges() + 2;
  ASSERT_OK_AND_ASSIGN(TimeStep t, env->Reset(4));
  const mjData& d = env->data();
  for (int i = 0; i < positions; ++i) EXPECT_EQ(t.observation[i], d.qpos[1 + i]) << i;
  for (int i = 0; i < positions + 1; ++i) EXPECT_EQ(t.observation[positions + i], d.qvel[i]) << i;
  PlaceInTheAir(*env, 1.5, 0.0, 15.0);
  ASSERT_OK_AND_ASSIGN(t, env->Step(ZeroAction()));
  EXPECT_EQ(t.observation[positions], 10.0);  // 15 m/s, clipped
  EXPECT_NEAR(env->data().qvel[0], 15.0, 1e-12);
  PlaceInTheAir(*env, 1.5, 0.0, -12.0);
  ASSERT_OK_AND_ASSIGN(t, env->Step(ZeroAction()));
  EXPECT_EQ(t.observation[positions], -10.0);
  EXPECT_NEAR(t.observation[positions + 1], -9.81 * 0.008, 1e-12);  // falling, unclipped
}

TEST_P(PlanarRunnerTest, InitialStateIsTheReferencePoseWithSmallUniformNoise) {
  auto env = MakeEnv();
  const mjModel& m = env->context_model();
  double lo = 1, hi = -1;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    ASSERT_THAT(env->Reset(seed), IsOk());
    const mjData& d = env->data();
    for (int i = 0; i < hinges() + 3; ++i) {
      const double q = d.qpos[i] - m.qpos0[i];
      EXPECT_LE(std::abs(q), 5e-3) << i;
      EXPECT_LE(std::abs(d.qvel[i]), 5e-3) << i;
      lo = std::min({lo, q, d.qvel[i]});
      hi = std::max({hi, q, d.qvel[i]});
    }
  }
  EXPECT_LT(lo, -4.9e-3);
  EXPECT_GT(hi, 4.9e-3);
}

// Without control the runner falls over; the episode runs on to the time limit regardless (the
// reference disables termination), paying no healthy reward once fallen.
TEST_P(PlanarRunnerTest, AFallenRunnerIsNotTerminated) {
  auto env = MakeEnv();
  ASSERT_OK_AND_ASSIGN(TimeStep t, env->Reset(1));
  int steps = 0, unhealthy = 0;
  while (!t.last()) {
    ASSERT_OK_AND_ASSIGN(t, env->Step(ZeroAction()));
    EXPECT_FALSE(t.terminated);
    EXPECT_EQ(t.discount, 1.0);
    if (!env->IsHealthy()) ++unhealthy;
    ++steps;
  }
  EXPECT_EQ(steps, 1000);
  EXPECT_TRUE(t.truncated);
  EXPECT_GT(unhealthy, 500);
  // at rest on the floor, the reward is ~0: no forward motion, no healthy bonus, no control
  EXPECT_NEAR(t.reward, 0.0, 0.05);
}

TEST_P(PlanarRunnerTest, ContextsEditGravityAndGearsAndRejectBadValuesBeforeAnyStep) {
  auto env = MakeEnv();
  ASSERT_THAT(env->SetContext(Context{{{"gravity", 4.91}, {"actuator_strength", 1.5}}}), IsOk());
  ASSERT_THAT(env->Reset(0), IsOk());
  EXPECT_EQ(env->model().opt.gravity[2], -4.91);
  for (int i = 0; i < hinges(); ++i) {
    EXPECT_DOUBLE_EQ(env->model().actuator_gear[6 * i], 1.5 * GetParam().gear) << i;
  }
  // errors name the field and the value
  EXPECT_THAT(env->SetContext(Context{{{"gravity", -1.0}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("gravity=-1")));
  EXPECT_THAT(env->SetContext(Context{{{"actuator_strength", 0.0}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("actuator_strength=0")));
  EXPECT_THAT(env->SetContext(Context{{{"length", 1.0}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("'length'")));
  EXPECT_EQ(env->context().Get("gravity", 0), 4.91);
  // a fresh env refuses the same before its first Reset
  auto fresh = MakeEnv();
  EXPECT_THAT(fresh->SetContext(Context{{{"gravity", NAN}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("gravity")));
  EXPECT_THAT(fresh->Step(ZeroAction()), StatusIs(absl::StatusCode::kFailedPrecondition, _));
}

TEST_P(PlanarRunnerTest, SameSeedSameEpisode) {
  auto a = MakeEnv();
  auto b = MakeEnv();
  ASSERT_OK_AND_ASSIGN(TimeStep ta, a->Reset(21));
  ASSERT_OK_AND_ASSIGN(TimeStep tb, b->Reset(21));
  EXPECT_EQ(ta.observation, tb.observation);
  Rng ra(4), rb(4);
  double ret = 0;
  while (!ta.last()) {
    std::vector<double> action_a(hinges()), action_b(hinges());
    for (double& x : action_a) x = ra.Uniform(-1, 1);
    for (double& x : action_b) x = rb.Uniform(-1, 1);
    ASSERT_OK_AND_ASSIGN(ta, a->Step(action_a));
    ASSERT_OK_AND_ASSIGN(tb, b->Step(action_b));
    ASSERT_EQ(ta.observation, tb.observation);
    ASSERT_EQ(ta.reward, tb.reward);
    ret += ta.reward;
  }
  std::printf("%s random play: return %.2f\n", GetParam().body().name.c_str(), ret);
  EXPECT_THAT(a->Step(ZeroAction()), StatusIs(absl::StatusCode::kFailedPrecondition, _));
}

// The other runner's MJCF has the wrong joints for this body: refused with the counts.
TEST_P(PlanarRunnerTest, RefusesAModelWithOtherJoints) {
  const PlanarRunnerBody body = GetParam().body();
  const char* other = body.name == "hopper" ? kWalker2dRunfile : kHopperRunfile;
  ASSERT_OK_AND_ASSIGN(std::string xml, ReadRunfile(other));
  EXPECT_THAT(PlanarRunnerEnv::Create(body, xml),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr(absl::StrCat(body.name, " MJCF must have ", body.num_hinges + 3,
                                              " single-dof joints"))));
}

INSTANTIATE_TEST_SUITE_P(
    Runners, PlanarRunnerTest,
    ::testing::Values(
        // hopper: healthy while its angle is in (-0.2, 0.2) and every speed below 100 m/s
        Runner{&HopperBody, kHopperRunfile, 200.0,
               {{1.5, 0.0, 2.0, 3.0}, {1.5, 0.0, 0.0, 1.0}, {1.5, 0.0, -1.5, -0.5},
                {1.5, 0.3, 2.0, 2.0}, {1.5, -0.3, 0.0, 0.0}, {1.5, 0.0, 99.0, 100.0},
                {1.5, 0.0, 150.0, 150.0}, {3.0, 0.0, 2.0, 3.0}},
               /*1e-3 (0.25 + 0.25 + 1)=*/1.5e-3, /*1e-3 (1 + 0.25 + 1)=*/2.25e-3},
        // walker2d: healthy while 0.8 < height < 2 and its angle is in (-1, 1)
        Runner{&Walker2dBody, kWalker2dRunfile, 100.0,
               {{1.5, 0.0, 2.0, 3.0}, {1.5, 0.0, 0.0, 1.0}, {1.5, 0.0, -1.5, -0.5},
                {1.5, 1.2, 2.0, 2.0}, {1.5, -1.2, 0.0, 0.0}, {2.1, 0.0, 2.0, 2.0}},
               /*1e-3 (0.25 + 0.25 + 1 + 0.09)=*/1.59e-3,
               /*1e-3 (1 + 0.25 + 1 + 0.09)=*/2.34e-3}),
    RunnerName);

}  // namespace
}  // namespace ctxrl::envs::mujoco
