#include "envs/mujoco/walker.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "base/check.h"
#include "base/rng.h"
#include "base/status_matchers.h"
#include "envs/env.h"
#include "envs/mujoco/model.h"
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
// the published gears, in actuator order: right hip, knee, ankle, left hip, knee, ankle
constexpr double kGears[6] = {100, 50, 20, 100, 50, 20};

std::unique_ptr<WalkerEnv> MakeEnv() {
  absl::StatusOr<std::string> xml = ReadRunfile(WalkerEnv::kRunfile);
  CTXRL_CHECK(xml.ok()) << xml.status().ToString();
  absl::StatusOr<std::unique_ptr<WalkerEnv>> env = WalkerEnv::Create(*xml);
  CTXRL_CHECK(env.ok()) << env.status().ToString();
  return *std::move(env);
}

Context Ctx(double gravity, double strength) {
  return Context{{{"gravity", gravity}, {"actuator_strength", strength}}};
}

std::vector<double> RandomAction(Rng& rng) {
  std::vector<double> a(6);
  for (double& x : a) x = rng.Uniform(-1, 1);
  return a;
}

TEST(WalkerTest, IsRegisteredWithTheSpecOfTheNotes) {
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Env> env, ::ctxrl::envs::MakeEnv("walker"));
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.name, "walker");
  EXPECT_EQ(spec.observation.dim, 24);
  EXPECT_EQ(spec.action.dim, 6);
  EXPECT_EQ(spec.max_episode_steps, 1000);
  ASSERT_EQ(spec.context_parameters.size(), 2u);
  EXPECT_EQ(spec.context_parameters[0].name, "gravity");
  EXPECT_EQ(spec.context_parameters[1].name, "actuator_strength");
}

TEST(WalkerTest, PhysicsConstantsOfTheModel) {
  auto env = MakeEnv();
  const mjModel& m = env->context_model();
  EXPECT_DOUBLE_EQ(m.opt.timestep, 0.0025);
  EXPECT_EQ(m.opt.integrator, mjINT_EULER);
  EXPECT_EQ(env->substeps(), 10);
  EXPECT_DOUBLE_EQ(m.opt.gravity[2], -9.81);
  ASSERT_EQ(m.nu, 6);
  ASSERT_EQ(m.nv, 9);
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(m.actuator_gear[6 * i], kGears[i]);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(m.dof_damping[i], 0.0);  // root joints
  for (int i = 3; i < 9; ++i) {
    EXPECT_DOUBLE_EQ(m.dof_damping[i], 0.1);
    EXPECT_DOUBLE_EQ(m.dof_armature[i], 0.01);
  }
  const int torso = mj_name2id(&m, mjOBJ_BODY, "torso");
  EXPECT_DOUBLE_EQ(m.body_pos[3 * torso + 2], 1.3);
}

TEST(WalkerTest, ObservationIsHeightOrientationsVelocity) {
  auto env = MakeEnv();
  ASSERT_THAT(env->Reset(2), IsOk());
  Rng rng(0);
  ASSERT_OK_AND_ASSIGN(TimeStep t, env->Step(RandomAction(rng)));
  const mjModel& m = env->model();
  const mjData& d = env->data();
  ASSERT_EQ(t.observation.size(), 24u);
  const int torso = mj_name2id(&m, mjOBJ_BODY, "torso");
  EXPECT_EQ(t.observation[0], d.xpos[3 * torso + 2]);
  const char* bodies[7] = {"torso",      "right_thigh", "right_leg", "right_foot",
                           "left_thigh", "left_leg",    "left_foot"};
  for (int i = 0; i < 7; ++i) {
    const int b = mj_name2id(&m, mjOBJ_BODY, bodies[i]);
    EXPECT_EQ(t.observation[1 + 2 * i], d.xmat[9 * b]) << bodies[i];
    EXPECT_EQ(t.observation[2 + 2 * i], d.xmat[9 * b + 2]) << bodies[i];
    // planar: every body turns about y only, so (xx, xz) = (cos, sin) of its pitch
    EXPECT_NEAR(std::hypot(t.observation[1 + 2 * i], t.observation[2 + 2 * i]), 1.0, 1e-9);
  }
  // the torso's pitch is -rooty (rooty turns about +y)
  EXPECT_NEAR(t.observation[1], std::cos(d.qpos[2]), 1e-9);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(t.observation[15 + i], d.qvel[i]);
}

TEST(WalkerTest, InitialStateRandomisesLimitedJointsAndThePitch) {
  auto env = MakeEnv();
  const mjModel& m = env->context_model();
  double min_pitch = 10, max_pitch = -10;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    ASSERT_THAT(env->Reset(seed), IsOk());
    const mjData& d = env->data();
    EXPECT_EQ(d.qpos[0], 0.0);  // rootz
    EXPECT_EQ(d.qpos[1], 0.0);  // rootx
    min_pitch = std::min(min_pitch, d.qpos[2]);
    max_pitch = std::max(max_pitch, d.qpos[2]);
    for (int j = 3; j < 9; ++j) {
      EXPECT_GE(d.qpos[j], m.jnt_range[2 * j]);
      EXPECT_LE(d.qpos[j], m.jnt_range[2 * j + 1]);
    }
    for (int i = 0; i < 9; ++i) EXPECT_EQ(d.qvel[i], 0.0);
  }
  EXPECT_GE(min_pitch, -kPi);
  EXPECT_LT(max_pitch, kPi);
  EXPECT_LT(min_pitch, -0.9 * kPi);
  EXPECT_GT(max_pitch, 0.9 * kPi);
  // the published joint ranges (degrees)
  EXPECT_NEAR(m.jnt_range[2 * 3], -20 * kPi / 180, 1e-12);
  EXPECT_NEAR(m.jnt_range[2 * 3 + 1], 100 * kPi / 180, 1e-12);
  EXPECT_NEAR(m.jnt_range[2 * 4], -150 * kPi / 180, 1e-12);
  EXPECT_NEAR(m.jnt_range[2 * 5 + 1], 45 * kPi / 180, 1e-12);
}

TEST(WalkerTest, RewardIsStandTimesMove) {
  auto env = MakeEnv();
  const mjModel& m = env->context_model();
  const int torso = mj_name2id(&m, mjOBJ_BODY, "torso");
  Rng rng(1);
  for (uint64_t seed = 0; seed < 5; ++seed) {
    ASSERT_THAT(env->Reset(seed), IsOk());
    for (int i = 0; i < 40; ++i) {
      ASSERT_OK_AND_ASSIGN(TimeStep t, env->Step(RandomAction(rng)));
      const mjData& d = env->data();
      // written out from dm_control's definitions; the centre-of-mass velocity from MuJoCo's
      // subtree velocities rather than the env's sensor
      const double h = t.observation[0];
      const double standing = h >= 1.2 ? 1.0 : std::pow(0.1, std::pow((1.2 - h) / 0.6, 2));
      const double upright = (1 + d.xmat[9 * torso + 8]) / 2;
      const double vx = d.subtree_linvel[3 * torso];
      const double move = vx >= 1 ? 1.0 : std::max(0.0, 1 - (1 - vx) / 0.5 * 0.5);
      EXPECT_NEAR(t.reward, (3 * standing + upright) / 4 * (5 * move + 1) / 6, 1e-9);
    }
  }
}

TEST(WalkerTest, InvalidContextsAreRejected) {
  auto env = MakeEnv();
  EXPECT_THAT(env->SetContext(Ctx(-1, 1)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("gravity")));
  EXPECT_THAT(env->SetContext(Ctx(9.81, 0)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("actuator_strength")));
  EXPECT_THAT(env->SetContext(Context{{{"length", 1.0}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("length")));
  EXPECT_THAT(env->SetContext(Ctx(0, 0.1)), IsOk());  // zero gravity is physical
  EXPECT_THAT(env->Step(std::vector<double>(6, 0.0)),
              StatusIs(absl::StatusCode::kFailedPrecondition, _));
  ASSERT_THAT(env->Reset(0), IsOk());
  EXPECT_THAT(env->Step(std::vector<double>(5, 0.0)),
              StatusIs(absl::StatusCode::kInvalidArgument, _));
  std::vector<double> nan_action(6, 0.0);
  nan_action[4] = std::nan("");
  EXPECT_THAT(env->Step(nan_action),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("action[4]")));
}

TEST(WalkerTest, SameSeedSameTrajectory) {
  auto a = MakeEnv();
  auto b = MakeEnv();
  ASSERT_THAT(a->SetContext(Ctx(12.0, 1.3)), IsOk());
  ASSERT_THAT(b->SetContext(Ctx(12.0, 1.3)), IsOk());
  ASSERT_OK_AND_ASSIGN(TimeStep ta, a->Reset(9));
  ASSERT_OK_AND_ASSIGN(TimeStep tb, b->Reset(9));
  EXPECT_EQ(ta.observation, tb.observation);
  Rng rng_a(3), rng_b(3);
  for (int i = 0; i < 300; ++i) {
    ASSERT_OK_AND_ASSIGN(ta, a->Step(RandomAction(rng_a)));
    ASSERT_OK_AND_ASSIGN(tb, b->Step(RandomAction(rng_b)));
    ASSERT_EQ(ta.observation, tb.observation) << "step " << i;
    ASSERT_EQ(ta.reward, tb.reward);
  }
  ASSERT_OK_AND_ASSIGN(tb, b->Reset(10));
  ASSERT_OK_AND_ASSIGN(ta, a->Reset(9));
  EXPECT_NE(ta.observation, tb.observation);
}

TEST(WalkerTest, FullRandomEpisodesUnderExtremeContextsStayHealthy) {
  auto env = MakeEnv();
  Rng rng(5);
  for (const Context& c : {Ctx(0.98, 0.1), Ctx(19.62, 2.0), Ctx(9.81, 1.0)}) {
    ASSERT_THAT(env->SetContext(c), IsOk());
    ASSERT_OK_AND_ASSIGN(TimeStep t, env->Reset(rng.NextU64()));
    int steps = 0;
    while (!t.last()) {
      absl::StatusOr<TimeStep> next = env->Step(RandomAction(rng));
      ASSERT_THAT(next, IsOk()) << c.ToString() << " step " << steps;
      t = *std::move(next);
      ++steps;
      ASSERT_FALSE(t.terminated);
    }
    EXPECT_EQ(steps, 1000);
    EXPECT_TRUE(t.truncated);
    EXPECT_EQ(t.discount, 1.0);
  }
}

// Without contacts, the only external force on the walker is gravity, so its centre of mass
// falls with acceleration exactly g: after one control step from rest its velocity is -g dt.
TEST(WalkerPhysicsTest, CentreOfMassFallsWithTheContextsGravity) {
  auto env = MakeEnv();
  int checked = 0;
  for (double g : {4.91, 9.81, 14.71}) {
    ASSERT_THAT(env->SetContext(Ctx(g, 1.0)), IsOk());
    for (uint64_t seed = 0; seed < 20; ++seed) {
      ASSERT_THAT(env->Reset(seed), IsOk());
      if (env->data().ncon > 0) continue;
      ASSERT_THAT(env->Step(std::vector<double>(6, 0.0)), IsOk());
      if (env->data().ncon > 0) continue;  // touched down during the step
      const int torso = mj_name2id(&env->model(), mjOBJ_BODY, "torso");
      EXPECT_NEAR(env->data().subtree_linvel[3 * torso + 2], -g * 0.025, 1e-9) << seed;
      ++checked;
    }
  }
  EXPECT_GE(checked, 6);  // several airborne starts per gravity
}

// The time until the torso has dropped 0.3 m below its start, zero action.
double TimeToDrop(WalkerEnv& env, uint64_t seed) {
  absl::StatusOr<TimeStep> t = env.Reset(seed);
  CTXRL_CHECK(t.ok());
  const double start = t->observation[0];
  for (int i = 1; i <= 200; ++i) {
    t = env.Step(std::vector<double>(6, 0.0));
    CTXRL_CHECK(t.ok()) << t.status().ToString();
    if (t->observation[0] < start - 0.3) return i * WalkerEnv::kControlTimestep;
  }
  return 1e9;
}

TEST(WalkerPhysicsTest, FallsSoonerUnderHigherGravity) {
  auto env = MakeEnv();
  int compared = 0;
  for (uint64_t seed = 0; seed < 10; ++seed) {
    std::vector<double> times;
    for (double g : {4.91, 9.81, 19.62}) {
      ASSERT_THAT(env->SetContext(Ctx(g, 1.0)), IsOk());
      times.push_back(TimeToDrop(*env, seed));
    }
    if (times[0] > 100) continue;  // this start never dropped 0.3 m
    ++compared;
    EXPECT_LT(times[1], times[0]) << "seed " << seed;
    EXPECT_LT(times[2], times[1]) << "seed " << seed;
  }
  EXPECT_GE(compared, 5);
}

TEST(WalkerPhysicsTest, ActuatorStrengthScalesTheJointTorques) {
  auto env = MakeEnv();
  const std::vector<double> action = {0.4, -0.7, 1.0, -0.2, 0.9, -1.0};
  for (double strength : {0.1, 0.5, 1.5, 2.0}) {
    ASSERT_THAT(env->SetContext(Ctx(9.81, strength)), IsOk());
    ASSERT_THAT(env->Reset(4), IsOk());
    ASSERT_THAT(env->Step(action), IsOk());
    // motors on hinges: torque = gear * strength * ctrl on the joint's dof (dofs 3..8)
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(env->data().qfrc_actuator[3 + i], kGears[i] * strength * action[i], 1e-9)
          << "strength " << strength << " actuator " << i;
    }
    for (int i = 0; i < 3; ++i) EXPECT_EQ(env->data().qfrc_actuator[i], 0.0);
  }
}

// The Euler path (mj_step2 ... mj_step1): a diverging step is an error, not a silent reset.
TEST(WalkerFailureTest, DivergingSimulationIsAnInternalErrorThatEndsTheEpisode) {
  ASSERT_OK_AND_ASSIGN(std::string xml, ReadRunfile(WalkerEnv::kRunfile));
  const std::string gear = "gear=\"100\"";
  ASSERT_NE(xml.find(gear), std::string::npos);
  xml.replace(xml.find(gear), gear.size(), "gear=\"1e30\"");
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<WalkerEnv> env, WalkerEnv::Create(xml));
  ASSERT_THAT(env->Reset(0), IsOk());
  EXPECT_THAT(env->Step(std::vector<double>(6, 1.0)),
              StatusIs(absl::StatusCode::kInternal, HasSubstr("walker at step 1")));
  EXPECT_THAT(env->Step(std::vector<double>(6, 0.0)),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("simulation failed")));
}

TEST(WalkerFailureTest, NanStateIsAnInternalError) {
  auto env = MakeEnv();
  ASSERT_THAT(env->Reset(0), IsOk());
  ASSERT_THAT(env->Step(std::vector<double>(6, 0.1)), IsOk());
  env->mutable_data().qpos[4] = std::nan("");
  EXPECT_THAT(env->Step(std::vector<double>(6, 0.1)),
              StatusIs(absl::StatusCode::kInternal, HasSubstr("QPOS")));
}

}  // namespace
}  // namespace ctxrl::envs::mujoco
