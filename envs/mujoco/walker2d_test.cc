#include "envs/mujoco/walker2d.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "base/check.h"
#include "base/rng.h"
#include "base/status_matchers.h"
#include "envs/env.h"
#include "envs/mujoco/model.h"
#include "envs/mujoco/model_ids.h"
#include "envs/registry.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::envs::mujoco {
namespace {

using ::ctxrl::testing::IsOk;
using ::ctxrl::testing::StatusIs;
using ::testing::_;
using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

std::unique_ptr<Walker2dEnv> MakeEnv() {
  absl::StatusOr<std::string> xml = ReadRunfile(Walker2dEnv::kRunfile);
  CTXRL_CHECK(xml.ok()) << xml.status().ToString();
  absl::StatusOr<std::unique_ptr<Walker2dEnv>> env = Walker2dEnv::Create(*xml);
  CTXRL_CHECK(env.ok()) << env.status().ToString();
  return *std::move(env);
}

// The mass of a capsule of radius r and half-length h at density 1000.
double CapsuleMass(double r, double h) { return 1000 * kPi * r * r * (2 * h + 4 * r / 3); }

// Holds the walker in the air (torso at `height`, leaning `angle` rad, every joint at 0: the
// feet clear the floor for height > 1.25 - 0.04), translating forward at `speed` as a rigid
// body, and recomputes the derived quantities as a Reset would.
void PlaceInTheAir(Walker2dEnv& env, double height, double angle, double speed) {
  mjData& d = env.mutable_data();
  for (int i = 0; i < 9; ++i) d.qpos[i] = d.qvel[i] = 0.0;
  d.qpos[1] = height;
  d.qpos[2] = angle;
  d.qvel[0] = speed;
  mj_forward(&env.model(), &d);
}

const std::vector<double> kZeroAction(6, 0.0);

TEST(Walker2dTest, IsRegisteredWithItsSpec) {
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Env> env, ::ctxrl::envs::MakeEnv("walker2d"));
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.name, "walker2d");
  EXPECT_EQ(spec.observation.dim, 17);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(spec.observation.maximum[i], INFINITY) << i;
  for (int i = 8; i < 17; ++i) {
    EXPECT_EQ(spec.observation.minimum[i], -10.0) << i;
    EXPECT_EQ(spec.observation.maximum[i], 10.0) << i;
  }
  EXPECT_EQ(spec.action.dim, 6);
  EXPECT_EQ(spec.max_episode_steps, 1000);
  ASSERT_EQ(spec.context_parameters.size(), 2u);
  EXPECT_EQ(spec.context_parameters[0].name, "gravity");
  EXPECT_EQ(spec.context_parameters[0].default_value, 9.81);
  EXPECT_EQ(spec.context_parameters[1].name, "actuator_strength");
  EXPECT_EQ(spec.context_parameters[1].default_value, 1.0);
}

// Gymnasium's walker2d_v5 numbers; masses by hand from the capsules at density 1000: torso
// r 0.05, h 0.2 -> 3.665 kg; thigh 0.05, 0.225 -> 4.058; leg 0.04, 0.25 -> 2.781; foot 0.06,
// 0.1 -> 3.167; 23.68 kg in all.
TEST(Walker2dTest, PhysicsConstantsOfTheModel) {
  auto env = MakeEnv();
  const mjModel& m = env->context_model();
  EXPECT_DOUBLE_EQ(m.opt.timestep, 0.002);
  EXPECT_EQ(m.opt.integrator, mjINT_RK4);
  EXPECT_EQ(env->substeps(), 4);
  EXPECT_DOUBLE_EQ(m.opt.gravity[2], -9.81);
  EXPECT_EQ(m.qpos0[1], 1.25);  // rootz's reference: qpos[1] is the torso's height
  double total = 0;
  for (int b = 0; b < m.nbody; ++b) total += m.body_mass[b];
  EXPECT_NEAR(total, 23.68, 5e-3);
  EXPECT_NEAR(total,
              CapsuleMass(0.05, 0.2) +
                  2 * (CapsuleMass(0.05, 0.225) + CapsuleMass(0.04, 0.25) + CapsuleMass(0.06, 0.1)),
              1e-9);
  for (const char* side : {"", "_left"}) {
    const std::string thigh = std::string("thigh") + side, leg = std::string("leg") + side,
                      foot = std::string("foot") + side;
    EXPECT_NEAR(m.body_mass[Id(m, mjOBJ_BODY, thigh.c_str())], 4.058, 5e-4);
    EXPECT_NEAR(m.body_mass[Id(m, mjOBJ_BODY, leg.c_str())], 2.781, 5e-4);
    EXPECT_NEAR(m.body_mass[Id(m, mjOBJ_BODY, foot.c_str())], 3.167, 5e-4);
    EXPECT_DOUBLE_EQ(m.geom_friction[3 * Id(m, mjOBJ_GEOM, (foot + "_geom").c_str())], 1.9);
    EXPECT_DOUBLE_EQ(m.geom_friction[3 * Id(m, mjOBJ_GEOM, (thigh + "_geom").c_str())], 0.9);
  }
  EXPECT_NEAR(m.body_mass[Id(m, mjOBJ_BODY, "torso")], 3.665, 5e-4);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(m.actuator_gear[6 * i], 100.0) << i;
    EXPECT_EQ(m.dof_damping[3 + i], 0.1) << i;
    EXPECT_EQ(m.dof_armature[3 + i], 0.01) << i;
  }
  for (int j = 0; j < 3; ++j) {
    EXPECT_FALSE(m.jnt_limited[j]);
    EXPECT_EQ(m.dof_damping[j], 0.0);
  }
  // the bodies collide with the floor only
  for (int g = 0; g < m.ngeom; ++g) {
    if (g == Id(m, mjOBJ_GEOM, "floor")) continue;
    EXPECT_EQ(m.geom_conaffinity[g], 0) << g;
  }
  // in the reference pose the feet's lowest points are 0.04 m above the floor: foot body at
  // z = 1.25 - 0.2 - 0.7 - 0.35 = 0, its capsule (horizontal, radius 0.06) 0.1 m above that
  MjDataPtr d = MakeData(m);
  mj_kinematics(&m, d.get());
  const int foot = Id(m, mjOBJ_GEOM, "foot_geom");
  EXPECT_NEAR(d->geom_xpos[3 * foot + 2] - m.geom_size[3 * foot], 0.04, 1e-12);
  EXPECT_NEAR(d->xpos[3 * Id(m, mjOBJ_BODY, "foot") + 0], 0.2, 1e-12);
}

TEST(Walker2dTest, HealthyIsTheOpenHeightAndAngleRanges) {
  EXPECT_TRUE(Walker2dEnv::IsHealthy(1.25, 0.0));
  EXPECT_TRUE(Walker2dEnv::IsHealthy(0.8 + 1e-9, 1.0 - 1e-9));
  EXPECT_TRUE(Walker2dEnv::IsHealthy(2.0 - 1e-9, -1.0 + 1e-9));
  EXPECT_FALSE(Walker2dEnv::IsHealthy(0.8, 0.0));
  EXPECT_FALSE(Walker2dEnv::IsHealthy(2.0, 0.0));
  EXPECT_FALSE(Walker2dEnv::IsHealthy(1.25, 1.0));
  EXPECT_FALSE(Walker2dEnv::IsHealthy(1.25, -1.0));
  EXPECT_FALSE(Walker2dEnv::IsHealthy(0.5, 0.0));
}

// reward = (x after - x before) / 0.008 + healthy - 1e-3 sum(a^2). In the air, translating at
// `speed` with every joint at 0 and no control, nothing but gravity acts (straight down), so the
// torso advances exactly speed * 0.008: the reward is speed + 1 when healthy, speed when not.
TEST(Walker2dTest, RewardIsForwardSpeedPlusHealthyMinusControlCost) {
  auto env = MakeEnv();
  ASSERT_THAT(env->Reset(0), IsOk());
  struct Case {
    double height, angle, speed, reward;
  };
  for (const Case& c :
       {Case{1.5, 0.0, 2.0, 3.0}, Case{1.5, 0.0, 0.0, 1.0}, Case{1.5, 0.0, -1.5, -0.5},
        Case{1.5, 1.2, 2.0, 2.0}, Case{1.5, -1.2, 0.0, 0.0}, Case{2.1, 0.0, 2.0, 2.0}}) {
    SCOPED_TRACE(::testing::Message()
                 << "height " << c.height << " angle " << c.angle << " speed " << c.speed);
    PlaceInTheAir(*env, c.height, c.angle, c.speed);
    ASSERT_OK_AND_ASSIGN(TimeStep t, env->Step(kZeroAction));
    EXPECT_NEAR(env->data().qpos[0], c.speed * 0.008, 1e-12);
    EXPECT_NEAR(t.reward, c.reward, 1e-9);
  }
  // the control cost: 1e-3 (0.25 + 0.25 + 1 + 0.09) = 1.59e-3 below forward + healthy
  const std::vector<double> action = {0.5, -0.5, 1.0, 0.3, 0.0, 0.0};
  PlaceInTheAir(*env, 1.5, 0.0, 2.0);
  ASSERT_OK_AND_ASSIGN(TimeStep t, env->Step(action));
  const double forward = env->data().qpos[0] / 0.008;
  EXPECT_NEAR(t.reward, forward + 1.0 - 1.59e-3, 1e-12);
  // an action outside the bounds is clipped first, and the cost is that of the clipped action
  PlaceInTheAir(*env, 1.5, 0.0, 2.0);
  ASSERT_OK_AND_ASSIGN(TimeStep at_bound, env->Step({1.0, -0.5, 1.0, 0.3, 0.0, 0.0}));
  PlaceInTheAir(*env, 1.5, 0.0, 2.0);
  ASSERT_OK_AND_ASSIGN(TimeStep clipped, env->Step({3.0, -0.5, 1.0, 0.3, 0.0, 0.0}));
  EXPECT_EQ(clipped.reward, at_bound.reward);
  EXPECT_NEAR(clipped.reward, env->data().qpos[0] / 0.008 + 1.0 - 2.34e-3, 1e-12);
}

TEST(Walker2dTest, ObservationIsPositionWithoutRootxThenClippedVelocity) {
  auto env = MakeEnv();
  ASSERT_OK_AND_ASSIGN(TimeStep t, env->Reset(4));
  const mjData& d = env->data();
  for (int i = 0; i < 8; ++i) EXPECT_EQ(t.observation[i], d.qpos[1 + i]) << i;
  for (int i = 0; i < 9; ++i) EXPECT_EQ(t.observation[8 + i], d.qvel[i]) << i;
  PlaceInTheAir(*env, 1.5, 0.0, 15.0);
  ASSERT_OK_AND_ASSIGN(t, env->Step(kZeroAction));
  EXPECT_EQ(t.observation[8], 10.0);  // 15 m/s, clipped
  EXPECT_NEAR(env->data().qvel[0], 15.0, 1e-12);
  PlaceInTheAir(*env, 1.5, 0.0, -12.0);
  ASSERT_OK_AND_ASSIGN(t, env->Step(kZeroAction));
  EXPECT_EQ(t.observation[8], -10.0);
  EXPECT_NEAR(t.observation[9], -9.81 * 0.008, 1e-12);  // falling, unclipped
}

TEST(Walker2dTest, InitialStateIsTheReferencePoseWithSmallUniformNoise) {
  auto env = MakeEnv();
  const mjModel& m = env->context_model();
  double lo = 1, hi = -1;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    ASSERT_THAT(env->Reset(seed), IsOk());
    const mjData& d = env->data();
    for (int i = 0; i < 9; ++i) {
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

// Without control the walker falls over; the episode runs on to the time limit regardless (the
// reference disables termination), paying no healthy reward once fallen.
TEST(Walker2dTest, AFallenWalkerIsNotTerminated) {
  auto env = MakeEnv();
  ASSERT_OK_AND_ASSIGN(TimeStep t, env->Reset(1));
  int steps = 0, unhealthy = 0;
  while (!t.last()) {
    ASSERT_OK_AND_ASSIGN(t, env->Step(kZeroAction));
    EXPECT_FALSE(t.terminated);
    EXPECT_EQ(t.discount, 1.0);
    if (!Walker2dEnv::IsHealthy(env->data().qpos[1], env->data().qpos[2])) ++unhealthy;
    ++steps;
  }
  EXPECT_EQ(steps, 1000);
  EXPECT_TRUE(t.truncated);
  EXPECT_GT(unhealthy, 500);
  // at rest on the floor, the reward is ~0: no forward motion, no healthy bonus, no control
  EXPECT_NEAR(t.reward, 0.0, 0.05);
}

TEST(Walker2dTest, ContextsEditGravityAndGears) {
  auto env = MakeEnv();
  ASSERT_THAT(env->SetContext(Context{{{"gravity", 4.91}, {"actuator_strength", 1.5}}}), IsOk());
  ASSERT_THAT(env->Reset(0), IsOk());
  EXPECT_EQ(env->model().opt.gravity[2], -4.91);
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(env->model().actuator_gear[6 * i], 150.0);
  EXPECT_THAT(env->SetContext(Context{{{"gravity", -1.0}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("gravity")));
  EXPECT_THAT(env->SetContext(Context{{{"actuator_strength", 0.0}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("actuator_strength")));
  EXPECT_EQ(env->context().Get("gravity", 0), 4.91);
}

TEST(Walker2dTest, SameSeedSameEpisode) {
  auto a = MakeEnv();
  auto b = MakeEnv();
  ASSERT_OK_AND_ASSIGN(TimeStep ta, a->Reset(21));
  ASSERT_OK_AND_ASSIGN(TimeStep tb, b->Reset(21));
  EXPECT_EQ(ta.observation, tb.observation);
  Rng ra(4), rb(4);
  double ret = 0;
  while (!ta.last()) {
    std::vector<double> action_a(6), action_b(6);
    for (double& x : action_a) x = ra.Uniform(-1, 1);
    for (double& x : action_b) x = rb.Uniform(-1, 1);
    ASSERT_OK_AND_ASSIGN(ta, a->Step(action_a));
    ASSERT_OK_AND_ASSIGN(tb, b->Step(action_b));
    ASSERT_EQ(ta.observation, tb.observation);
    ASSERT_EQ(ta.reward, tb.reward);
    ret += ta.reward;
  }
  std::printf("random play: return %.2f\n", ret);
  EXPECT_THAT(a->Step(kZeroAction), StatusIs(absl::StatusCode::kFailedPrecondition, _));
}

}  // namespace
}  // namespace ctxrl::envs::mujoco
