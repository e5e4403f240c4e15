#include "envs/mujoco/hopper.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "base/check.h"
#include "base/rng.h"
#include "absl/types/span.h"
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

std::unique_ptr<HopperEnv> MakeEnv() {
  absl::StatusOr<std::string> xml = ReadRunfile(HopperEnv::kRunfile);
  CTXRL_CHECK(xml.ok()) << xml.status().ToString();
  absl::StatusOr<std::unique_ptr<HopperEnv>> env = HopperEnv::Create(*xml);
  CTXRL_CHECK(env.ok()) << env.status().ToString();
  return *std::move(env);
}

// The mass of a capsule of radius r and half-length h at density 1000.
double CapsuleMass(double r, double h) { return 1000 * kPi * r * r * (2 * h + 4 * r / 3); }

// By hand from the capsules: torso r 0.05, h 0.2 -> 3.665 kg; thigh 0.05, 0.225 -> 4.058; leg
// 0.04, 0.25 -> 2.781; foot 0.06, 0.195 -> 5.316; 15.82 kg in all.
const double kTotalMass = CapsuleMass(0.05, 0.2) + CapsuleMass(0.05, 0.225) +
                          CapsuleMass(0.04, 0.25) + CapsuleMass(0.06, 0.195);

void ExpectTheHandComputedMasses(const mjModel& m) {
  EXPECT_NEAR(m.body_mass[Id(m, mjOBJ_BODY, "torso")], 3.665, 5e-4);
  EXPECT_NEAR(m.body_mass[Id(m, mjOBJ_BODY, "thigh")], 4.058, 5e-4);
  EXPECT_NEAR(m.body_mass[Id(m, mjOBJ_BODY, "leg")], 2.781, 5e-4);
  EXPECT_NEAR(m.body_mass[Id(m, mjOBJ_BODY, "foot")], 5.316, 5e-4);
  double total = 0;
  for (int b = 0; b < m.nbody; ++b) total += m.body_mass[b];
  EXPECT_NEAR(total, 15.82, 5e-3);
  EXPECT_NEAR(total, kTotalMass, 1e-9);
}

// Holds the hopper in the air (torso at `height`, leaning `angle` rad, every joint at 0: the foot
// clears the floor for height > 1.25 - 0.04), translating forward at `speed` as a rigid body,
// and recomputes the derived quantities as a Reset would.
void PlaceInTheAir(HopperEnv& env, double height, double angle, double speed) {
  mjData& d = env.mutable_data();
  for (int i = 0; i < 6; ++i) d.qpos[i] = d.qvel[i] = 0.0;
  d.qpos[1] = height;
  d.qpos[2] = angle;
  d.qvel[0] = speed;
  mj_forward(&env.model(), &d);
}

const std::vector<double> kZeroAction(3, 0.0);

TEST(HopperTest, IsRegisteredWithItsSpec) {
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Env> env, ::ctxrl::envs::MakeEnv("hopper"));
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.name, "hopper");
  EXPECT_EQ(spec.observation.dim, 11);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(spec.observation.maximum[i], INFINITY) << i;
  for (int i = 5; i < 11; ++i) {
    EXPECT_EQ(spec.observation.minimum[i], -10.0) << i;
    EXPECT_EQ(spec.observation.maximum[i], 10.0) << i;
  }
  EXPECT_EQ(spec.action.dim, 3);
  EXPECT_EQ(spec.max_episode_steps, 1000);
  ASSERT_EQ(spec.context_parameters.size(), 2u);
  EXPECT_EQ(spec.context_parameters[0].name, "gravity");
  EXPECT_EQ(spec.context_parameters[0].default_value, 9.81);
  EXPECT_EQ(spec.context_parameters[1].name, "actuator_strength");
  EXPECT_EQ(spec.context_parameters[1].default_value, 1.0);
}

// Gymnasium's hopper numbers (docs/environments.md, "Hopper").
TEST(HopperTest, PhysicsConstantsOfTheModel) {
  auto env = MakeEnv();
  const mjModel& m = env->context_model();
  EXPECT_DOUBLE_EQ(m.opt.timestep, 0.002);
  EXPECT_EQ(m.opt.integrator, mjINT_RK4);
  EXPECT_EQ(env->substeps(), 4);
  EXPECT_DOUBLE_EQ(m.opt.gravity[2], -9.81);
  EXPECT_EQ(m.qpos0[1], 1.25);  // rootz's reference: qpos[1] is the torso's height
  ExpectTheHandComputedMasses(m);
  for (const char* geom : {"torso_geom", "thigh_geom", "leg_geom"}) {
    EXPECT_DOUBLE_EQ(m.geom_friction[3 * Id(m, mjOBJ_GEOM, geom)], 0.9) << geom;
  }
  EXPECT_DOUBLE_EQ(m.geom_friction[3 * Id(m, mjOBJ_GEOM, "foot_geom")], 2.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(m.actuator_gear[6 * i], 200.0) << i;
    EXPECT_EQ(m.actuator_ctrlrange[2 * i], -1.0) << i;
    EXPECT_EQ(m.actuator_ctrlrange[2 * i + 1], 1.0) << i;
    EXPECT_EQ(m.dof_damping[3 + i], 1.0) << i;
    EXPECT_EQ(m.dof_armature[3 + i], 1.0) << i;
    EXPECT_TRUE(m.jnt_limited[3 + i]) << i;
  }
  for (int j = 0; j < 3; ++j) {
    EXPECT_FALSE(m.jnt_limited[j]);
    EXPECT_EQ(m.dof_damping[j], 0.0);
    EXPECT_EQ(m.dof_armature[j], 0.0);
  }
  // every geom collides with every other one; the bodies' contacts are frictionless among
  // themselves (condim 1) and soft; the floor's condim 3 gives their floor contacts friction
  for (int g = 0; g < m.ngeom; ++g) {
    EXPECT_EQ(m.geom_contype[g], 1) << g;
    EXPECT_EQ(m.geom_conaffinity[g], 1) << g;
    if (g == Id(m, mjOBJ_GEOM, "floor")) {
      EXPECT_EQ(m.geom_condim[g], 3);
      continue;
    }
    EXPECT_EQ(m.geom_condim[g], 1) << g;
    EXPECT_DOUBLE_EQ(m.geom_margin[g], 0.001) << g;
    EXPECT_DOUBLE_EQ(m.geom_solref[mjNREF * g], 0.02) << g;
    EXPECT_DOUBLE_EQ(m.geom_solref[mjNREF * g + 1], 1.0) << g;
    EXPECT_DOUBLE_EQ(m.geom_solimp[mjNIMP * g], 0.8) << g;
    EXPECT_DOUBLE_EQ(m.geom_solimp[mjNIMP * g + 2], 0.01) << g;
  }
  // in the reference pose the foot's lowest points are 0.04 m above the floor (foot body at
  // z = 1.25 - 0.2 - 0.7 - 0.35 = 0, its horizontal capsule of radius 0.06 0.1 m above that), and
  // it reaches from 0.13 m behind the ankle (x = 0) to 0.26 m in front of it
  MjDataPtr d = MakeData(m);
  mj_kinematics(&m, d.get());
  const int foot = Id(m, mjOBJ_GEOM, "foot_geom");
  EXPECT_NEAR(d->geom_xpos[3 * foot + 2] - m.geom_size[3 * foot], 0.04, 1e-12);
  EXPECT_NEAR(d->geom_xpos[3 * foot + 0] - m.geom_size[3 * foot + 1], -0.13, 1e-12);
  EXPECT_NEAR(d->geom_xpos[3 * foot + 0] + m.geom_size[3 * foot + 1], 0.26, 1e-12);
  EXPECT_NEAR(d->xanchor[3 * Id(m, mjOBJ_JOINT, "foot_joint") + 0], 0.0, 1e-12);
  EXPECT_NEAR(d->xanchor[3 * Id(m, mjOBJ_JOINT, "foot_joint") + 2], 0.1, 1e-12);
}

// The contexts leave the masses alone (no recompile) and scale what they act through: at rest
// the generalised gravity force on rootz (a vertical slide carrying the whole hopper) is the
// total weight, 15.82 kg x g, and a full control gives 200 x strength N m at each joint.
TEST(HopperTest, MassesWeightAndTorquesAtTwoContexts) {
  auto env = MakeEnv();
  struct Case {
    double gravity, strength;
  };
  for (const Case& c : {Case{4.91, 0.5}, Case{14.71, 1.5}}) {
    SCOPED_TRACE(::testing::Message() << "gravity " << c.gravity << " strength " << c.strength);
    ASSERT_THAT(
        env->SetContext(Context{{{"gravity", c.gravity}, {"actuator_strength", c.strength}}}),
        IsOk());
    ASSERT_THAT(env->Reset(0), IsOk());
    const mjModel& m = env->model();
    ExpectTheHandComputedMasses(m);
    PlaceInTheAir(*env, 1.5, 0.0, 0.0);
    mjData& d = env->mutable_data();
    EXPECT_NEAR(d.qfrc_bias[1], kTotalMass * c.gravity, 1e-9);
    for (int i = 0; i < 3; ++i) d.ctrl[i] = 1.0;
    mj_forward(&m, &d);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(d.qfrc_actuator[3 + i], 200.0 * c.strength, 1e-9) << i;
    }
  }
}

TEST(HopperTest, HealthyIsGymnasiumsStateHeightAndAngleRanges) {
  using State = std::array<double, 6>;
  auto healthy = [](const State& qpos, const State& qvel) {
    return HopperEnv::IsHealthy(qpos, qvel);
  };
  const State pose = {0, 1.25, 0, 0, 0, 0};
  const State rest = {0, 0, 0, 0, 0, 0};
  EXPECT_TRUE(healthy(pose, rest));
  // height: above 0.7 (strict), no upper limit; rootz is not part of the state range
  EXPECT_TRUE(healthy({0, 0.7 + 1e-9, 0, 0, 0, 0}, rest));
  EXPECT_FALSE(healthy({0, 0.7, 0, 0, 0, 0}, rest));
  EXPECT_TRUE(healthy({0, 150, 0, 0, 0, 0}, rest));
  // angle: in (-0.2, 0.2)
  EXPECT_TRUE(healthy({0, 1.25, 0.2 - 1e-9, 0, 0, 0}, rest));
  EXPECT_TRUE(healthy({0, 1.25, -0.2 + 1e-9, 0, 0, 0}, rest));
  EXPECT_FALSE(healthy({0, 1.25, 0.2, 0, 0, 0}, rest));
  EXPECT_FALSE(healthy({0, 1.25, -0.2, 0, 0, 0}, rest));
  // rootx is not part of the state range either
  EXPECT_TRUE(healthy({1000, 1.25, 0, 0, 0, 0}, rest));
  // the joint angles and every velocity, the forward speed included: in (-100, 100)
  EXPECT_FALSE(healthy({0, 1.25, 0, 100, 0, 0}, rest));
  EXPECT_FALSE(healthy({0, 1.25, 0, 0, 0, -100}, rest));
  EXPECT_TRUE(healthy(pose, {100 - 1e-9, 0, 0, 0, 0, 0}));
  EXPECT_FALSE(healthy(pose, {100, 0, 0, 0, 0, 0}));
  EXPECT_FALSE(healthy(pose, {0, -100, 0, 0, 0, 0}));
  EXPECT_FALSE(healthy(pose, {0, 0, 0, 0, 0, 100}));
}

// reward = (x after - x before) / 0.008 + healthy - 1e-3 sum(a^2). In the air, translating at
// `speed` with every joint at 0 and no control, nothing but gravity acts (straight down), so the
// torso advances exactly speed * 0.008: the reward is speed + 1 when healthy, speed when not
// (leaning 0.3 rad; or a forward speed of 100 m/s or more, outside Gymnasium's state range).
TEST(HopperTest, RewardIsForwardSpeedPlusHealthyMinusControlCost) {
  auto env = MakeEnv();
  ASSERT_THAT(env->Reset(0), IsOk());
  struct Case {
    double height, angle, speed, reward;
  };
  for (const Case& c :
       {Case{1.5, 0.0, 2.0, 3.0}, Case{1.5, 0.0, 0.0, 1.0}, Case{1.5, 0.0, -1.5, -0.5},
        Case{1.5, 0.3, 2.0, 2.0}, Case{1.5, -0.3, 0.0, 0.0}, Case{1.5, 0.0, 99.0, 100.0},
        Case{1.5, 0.0, 150.0, 150.0}, Case{3.0, 0.0, 2.0, 3.0}}) {
    SCOPED_TRACE(::testing::Message()
                 << "height " << c.height << " angle " << c.angle << " speed " << c.speed);
    PlaceInTheAir(*env, c.height, c.angle, c.speed);
    ASSERT_OK_AND_ASSIGN(TimeStep t, env->Step(kZeroAction));
    EXPECT_NEAR(env->data().qpos[0], c.speed * 0.008, 1e-12);
    EXPECT_NEAR(t.reward, c.reward, 1e-9);
  }
  // the control cost: 1e-3 (0.25 + 0.25 + 1) = 1.5e-3 below forward + healthy
  const std::vector<double> action = {0.5, -0.5, 1.0};
  PlaceInTheAir(*env, 1.5, 0.0, 2.0);
  ASSERT_OK_AND_ASSIGN(TimeStep t, env->Step(action));
  const double forward = env->data().qpos[0] / 0.008;
  EXPECT_NEAR(t.reward, forward + 1.0 - 1.5e-3, 1e-12);
  // an action outside the bounds is clipped first, and the cost is that of the clipped action:
  // 1e-3 (1 + 0.25 + 1) = 2.25e-3
  PlaceInTheAir(*env, 1.5, 0.0, 2.0);
  ASSERT_OK_AND_ASSIGN(TimeStep at_bound, env->Step({1.0, -0.5, 1.0}));
  PlaceInTheAir(*env, 1.5, 0.0, 2.0);
  ASSERT_OK_AND_ASSIGN(TimeStep clipped, env->Step({3.0, -0.5, 1.0}));
  EXPECT_EQ(clipped.reward, at_bound.reward);
  EXPECT_NEAR(clipped.reward, env->data().qpos[0] / 0.008 + 1.0 - 2.25e-3, 1e-12);
}

TEST(HopperTest, ObservationIsPositionWithoutRootxThenClippedVelocity) {
  auto env = MakeEnv();
  ASSERT_OK_AND_ASSIGN(TimeStep t, env->Reset(4));
  const mjData& d = env->data();
  for (int i = 0; i < 5; ++i) EXPECT_EQ(t.observation[i], d.qpos[1 + i]) << i;
  for (int i = 0; i < 6; ++i) EXPECT_EQ(t.observation[5 + i], d.qvel[i]) << i;
  PlaceInTheAir(*env, 1.5, 0.0, 15.0);
  ASSERT_OK_AND_ASSIGN(t, env->Step(kZeroAction));
  EXPECT_EQ(t.observation[5], 10.0);  // 15 m/s, clipped
  EXPECT_NEAR(env->data().qvel[0], 15.0, 1e-12);
  PlaceInTheAir(*env, 1.5, 0.0, -12.0);
  ASSERT_OK_AND_ASSIGN(t, env->Step(kZeroAction));
  EXPECT_EQ(t.observation[5], -10.0);
  EXPECT_NEAR(t.observation[6], -9.81 * 0.008, 1e-12);  // falling, unclipped
}

TEST(HopperTest, InitialStateIsTheReferencePoseWithSmallUniformNoise) {
  auto env = MakeEnv();
  const mjModel& m = env->context_model();
  double lo = 1, hi = -1;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    ASSERT_THAT(env->Reset(seed), IsOk());
    const mjData& d = env->data();
    for (int i = 0; i < 6; ++i) {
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

// Without control the hopper falls over; the episode runs on to the time limit
// regardless (the reference disables termination), paying no healthy reward once fallen.
TEST(HopperTest, AFallenHopperIsNotTerminated) {
  auto env = MakeEnv();
  ASSERT_OK_AND_ASSIGN(TimeStep t, env->Reset(1));
  int steps = 0, unhealthy = 0;
  while (!t.last()) {
    ASSERT_OK_AND_ASSIGN(t, env->Step(kZeroAction));
    EXPECT_FALSE(t.terminated);
    EXPECT_EQ(t.discount, 1.0);
    const mjData& d = env->data();
    if (!HopperEnv::IsHealthy(absl::MakeConstSpan(d.qpos, 6), absl::MakeConstSpan(d.qvel, 6))) {
      ++unhealthy;
    }
    ++steps;
  }
  EXPECT_EQ(steps, 1000);
  EXPECT_TRUE(t.truncated);
  EXPECT_GT(unhealthy, 500);
  // at rest on the floor, the reward is ~0: no forward motion, no healthy bonus, no control
  EXPECT_NEAR(t.reward, 0.0, 0.05);
}

TEST(HopperTest, ContextsEditGravityAndGearsAndRejectBadValuesBeforeAnyStep) {
  auto env = MakeEnv();
  ASSERT_THAT(env->SetContext(Context{{{"gravity", 4.91}, {"actuator_strength", 1.5}}}), IsOk());
  ASSERT_THAT(env->Reset(0), IsOk());
  EXPECT_EQ(env->model().opt.gravity[2], -4.91);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(env->model().actuator_gear[6 * i], 300.0);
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
  EXPECT_THAT(fresh->Step(kZeroAction), StatusIs(absl::StatusCode::kFailedPrecondition, _));
}

TEST(HopperTest, SameSeedSameEpisode) {
  auto a = MakeEnv();
  auto b = MakeEnv();
  ASSERT_OK_AND_ASSIGN(TimeStep ta, a->Reset(21));
  ASSERT_OK_AND_ASSIGN(TimeStep tb, b->Reset(21));
  EXPECT_EQ(ta.observation, tb.observation);
  Rng ra(4), rb(4);
  double ret = 0;
  while (!ta.last()) {
    std::vector<double> action_a(3), action_b(3);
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
