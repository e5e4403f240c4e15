#include "envs/mujoco/cheetah.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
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
using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadius = 0.046;  // m, every capsule
constexpr double kDeg = kPi / 180;

std::unique_ptr<CheetahEnv> MakeEnv(const std::string& xml_override = "") {
  std::string xml = xml_override;
  if (xml.empty()) {
    absl::StatusOr<std::string> read = ReadRunfile(CheetahEnv::kRunfile);
    CTXRL_CHECK(read.ok()) << read.status().ToString();
    xml = *read;
  }
  absl::StatusOr<std::unique_ptr<CheetahEnv>> env = CheetahEnv::Create(xml);
  CTXRL_CHECK(env.ok()) << env.status().ToString();
  return *std::move(env);
}

Context Ctx(double length, double action_factor) {
  return Context{{{"length", length}, {"action_factor", action_factor}}};
}

// The volume of a capsule of radius 0.046 and half-length h: pi r^2 (2h + 4r/3).
double CapsuleVolume(double h) { return kPi * kRadius * kRadius * (2 * h + 4 * kRadius / 3); }

// The leg capsules' half-lengths at L = 1, in CheetahEnv::kLegs order.
constexpr double kHalfLengths[6] = {0.145, 0.15, 0.094, 0.133, 0.106, 0.07};

// By hand: the compiler gives each body the mass of its geoms at density 1000, then scales all
// of them so that the total is 14 kg, so body i weighs 14 V_i / sum V (the torso body holds the
// torso capsule, half-length 0.5, and the head, 0.15; leg j's capsule has half-length h_j L).
double TorsoMassByHand(double length) {
  double legs = 0;
  for (double h : kHalfLengths) legs += CapsuleVolume(h * length);
  const double torso = CapsuleVolume(0.5) + CapsuleVolume(0.15);
  return 14 * torso / (torso + legs);
}

std::vector<std::vector<double>> Rollout(Env& env, uint64_t seed, int steps,
                                         const std::vector<std::vector<double>>& actions) {
  std::vector<std::vector<double>> observations;
  absl::StatusOr<TimeStep> t = env.Reset(seed);
  CTXRL_CHECK(t.ok()) << t.status().ToString();
  observations.push_back(t->observation);
  for (int i = 0; i < steps; ++i) {
    t = env.Step(actions[static_cast<size_t>(i) % actions.size()]);
    CTXRL_CHECK(t.ok()) << t.status().ToString();
    observations.push_back(t->observation);
  }
  return observations;
}

// Puts the cheetah in its reference pose (every joint angle 0), lifted 1 m (torso at 1.7 m, all
// of it clear of the floor up to L = 1.7), moving forward as a rigid body at `speed`, and
// recomputes the derived quantities as a Reset would.
void PlaceInTheAir(CheetahEnv& env, double speed) {
  mjData& d = env.mutable_data();
  for (int i = 0; i < 9; ++i) d.qpos[i] = d.qvel[i] = 0.0;
  d.qpos[1] = 1.0;    // rootz
  d.qvel[0] = speed;  // rootx
  mj_forward(&env.model(), &d);
}

const std::vector<double> kZeroAction(6, 0.0);

TEST(CheetahTest, IsRegisteredWithItsSpec) {
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Env> env, ::ctxrl::envs::MakeEnv("cheetah_run"));
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.name, "cheetah_run");
  EXPECT_EQ(spec.observation.dim, 17);
  EXPECT_EQ(spec.action.dim, 6);
  EXPECT_EQ(spec.action.minimum, std::vector<double>(6, -1.0));
  EXPECT_EQ(spec.action.maximum, std::vector<double>(6, 1.0));
  EXPECT_EQ(spec.max_episode_steps, 1000);
  ASSERT_EQ(spec.context_parameters.size(), 2u);
  EXPECT_EQ(spec.context_parameters[0].name, "length");
  EXPECT_EQ(spec.context_parameters[0].default_value, 1.0);
  EXPECT_EQ(spec.context_parameters[0].min_value, 0.1);
  EXPECT_EQ(spec.context_parameters[0].max_value, 2.0);
  EXPECT_EQ(spec.context_parameters[1].name, "action_factor");
  EXPECT_EQ(spec.context_parameters[1].default_value, 1.0);
  EXPECT_EQ(spec.context_parameters[1].allowed_values, (std::vector<double>{-1.0, 1.0}));
}

TEST(CheetahTest, PhysicsConstantsOfTheModel) {
  auto env = MakeEnv();
  const mjModel& m = env->context_model();
  EXPECT_DOUBLE_EQ(m.opt.timestep, 0.01);
  EXPECT_EQ(m.opt.integrator, mjINT_EULER);
  EXPECT_EQ(env->substeps(), 1);
  EXPECT_DOUBLE_EQ(m.opt.gravity[2], -9.81);
  ASSERT_EQ(m.nq, 9);
  ASSERT_EQ(m.nv, 9);
  ASSERT_EQ(m.nu, 6);
  // root joints: rootx, rootz (slides), rooty; free of springs, damping and armature
  EXPECT_EQ(m.jnt_type[Id(m, mjOBJ_JOINT, "rootx")], mjJNT_SLIDE);
  EXPECT_EQ(m.jnt_type[Id(m, mjOBJ_JOINT, "rootz")], mjJNT_SLIDE);
  EXPECT_EQ(m.jnt_type[Id(m, mjOBJ_JOINT, "rooty")], mjJNT_HINGE);
  for (int j = 0; j < 3; ++j) {
    EXPECT_FALSE(m.jnt_limited[j]) << j;
    EXPECT_EQ(m.jnt_stiffness[j], 0.0) << j;
    EXPECT_EQ(m.dof_damping[j], 0.0) << j;
    EXPECT_EQ(m.dof_armature[j], 0.0) << j;
  }
  // the legs, in action order: range (deg), stiffness, damping, gear
  struct Leg {
    double lo, hi, stiffness, damping, gear;
  };
  const Leg legs[6] = {{-30, 60, 240, 6, 120},   {-50, 50, 180, 4.5, 90}, {-230, 50, 120, 3, 60},
                       {-57, 0.4, 180, 4.5, 90}, {-70, 50, 120, 3, 60},   {-28, 28, 60, 1.5, 30}};
  for (int i = 0; i < 6; ++i) {
    SCOPED_TRACE(CheetahEnv::kLegs[i]);
    const int j = Id(m, mjOBJ_JOINT, CheetahEnv::kLegs[i]);
    EXPECT_EQ(j, 3 + i);
    EXPECT_TRUE(m.jnt_limited[j]);
    EXPECT_NEAR(m.jnt_range[2 * j], legs[i].lo * kDeg, 1e-12);
    EXPECT_NEAR(m.jnt_range[2 * j + 1], legs[i].hi * kDeg, 1e-12);
    EXPECT_EQ(m.jnt_stiffness[j], legs[i].stiffness);
    EXPECT_EQ(m.qpos_spring[j], 0.0);
    EXPECT_EQ(m.dof_damping[j], legs[i].damping);
    EXPECT_DOUBLE_EQ(m.dof_armature[j], 0.1);
    EXPECT_EQ(m.actuator_gear[6 * i], legs[i].gear);
    EXPECT_EQ(m.actuator_trnid[2 * i], j);
    EXPECT_EQ(m.actuator_ctrlrange[2 * i], -1.0);
    EXPECT_EQ(m.actuator_ctrlrange[2 * i + 1], 1.0);
    const int g = Id(m, mjOBJ_GEOM, CheetahEnv::kLegs[i]);
    EXPECT_DOUBLE_EQ(m.geom_friction[3 * g], 0.4);
    EXPECT_EQ(m.geom_contype[g], 1);
    EXPECT_EQ(m.geom_conaffinity[g], 1);
  }
  // the floor keeps MuJoCo's default friction of 1
  EXPECT_EQ(m.geom_friction[3 * Id(m, mjOBJ_GEOM, "ground")], 1.0);
}

// Masses at L = 1, 0.4, 1.6 against the published table (rounded to 4 significant digits, so
// checked to 1e-3) and against the formula by hand (tightly): the total is always 14 kg, so the
// torso gets lighter as the legs grow.
TEST(CheetahTest, LengthScalesTheLegsAndTheTotalMassStays) {
  struct Row {
    double length, torso;
    std::vector<double> legs;  // kLegs order; empty where not listed
  };
  auto env = MakeEnv();
  for (const Row& row : {Row{1.0, 6.250, {1.544, 1.587, 1.095, 1.438, 1.201, 0.885}},
                         Row{0.4, 8.479, {}}, Row{1.6, 4.949, {}}}) {
    SCOPED_TRACE(row.length);
    const double l = row.length;
    ASSERT_OK_AND_ASSIGN(MjModelPtr m, env->BuildModel(Ctx(l, 1)));
    double total = 0;
    for (int b = 0; b < m->nbody; ++b) total += m->body_mass[b];
    EXPECT_NEAR(total, 14.0, 1e-9);
    const double torso = m->body_mass[Id(*m, mjOBJ_BODY, "torso")];
    EXPECT_NEAR(torso, row.torso, 1e-3);
    EXPECT_NEAR(torso / TorsoMassByHand(l), 1.0, 1e-9);
    for (size_t i = 0; i < row.legs.size(); ++i) {
      EXPECT_NEAR(m->body_mass[Id(*m, mjOBJ_BODY, CheetahEnv::kLegs[i])], row.legs[i], 1e-3)
          << CheetahEnv::kLegs[i];
    }
    for (int i = 0; i < 6; ++i) {
      const double leg = m->body_mass[Id(*m, mjOBJ_BODY, CheetahEnv::kLegs[i])];
      EXPECT_NEAR(leg / torso,
                  CapsuleVolume(kHalfLengths[i] * l) / (CapsuleVolume(0.5) + CapsuleVolume(0.15)),
                  1e-9)
          << CheetahEnv::kLegs[i];
      const int g = Id(*m, mjOBJ_GEOM, CheetahEnv::kLegs[i]);
      EXPECT_NEAR(m->geom_size[3 * g + 1], kHalfLengths[i] * l, 1e-12);
      EXPECT_DOUBLE_EQ(m->geom_size[3 * g], kRadius);  // radii stay
    }
    // body positions: the shins and feet scale in x and z, the hips stay at the torso's ends
    const double* bthigh = m->body_pos + 3 * Id(*m, mjOBJ_BODY, "bthigh");
    const double* bshin = m->body_pos + 3 * Id(*m, mjOBJ_BODY, "bshin");
    const double* ffoot = m->body_pos + 3 * Id(*m, mjOBJ_BODY, "ffoot");
    EXPECT_EQ(bthigh[0], -0.5);
    EXPECT_EQ(bthigh[2], 0.0);
    EXPECT_NEAR(bshin[0], 0.16 * l, 1e-15);
    EXPECT_NEAR(bshin[2], -0.25 * l, 1e-15);
    EXPECT_NEAR(ffoot[0], 0.13 * l, 1e-15);
    EXPECT_NEAR(ffoot[2], -0.18 * l, 1e-15);
    // unscaled: the torso and head
    EXPECT_DOUBLE_EQ(m->geom_size[3 * Id(*m, mjOBJ_GEOM, "torso") + 1], 0.5);
    EXPECT_DOUBLE_EQ(m->geom_size[3 * Id(*m, mjOBJ_GEOM, "head") + 1], 0.15);
  }
}

// In the reference pose the feet's world positions follow the chain of body offsets by hand:
// back foot at (-0.5 + (0.16 - 0.28) L, 0.7 - (0.25 + 0.14) L), front foot at
// (0.5 + (-0.14 + 0.13) L, 0.7 - (0.24 + 0.18) L). The back foot's lowest point (its capsule's
// centre 0.097 L lower, tilted 15 degrees from vertical, minus the radius) is
// 0.7 - (0.487 + 0.094 cos 15deg) L - 0.046: 0.076 m above the floor at L = 1, 0.039 m inside it
// at L = 1.2 (the settling at reset takes care of that).
TEST(CheetahTest, FeetPositionsInTheReferencePoseFollowTheLength) {
  auto env = MakeEnv();
  for (double l : {1.0, 1.2, 0.6}) {
    SCOPED_TRACE(l);
    ASSERT_OK_AND_ASSIGN(MjModelPtr m, env->BuildModel(Ctx(l, 1)));
    MjDataPtr d = MakeData(*m);
    mj_kinematics(m.get(), d.get());
    const double* bfoot = d->xpos + 3 * Id(*m, mjOBJ_BODY, "bfoot");
    const double* ffoot = d->xpos + 3 * Id(*m, mjOBJ_BODY, "ffoot");
    EXPECT_NEAR(bfoot[0], -0.5 - 0.12 * l, 1e-12);
    EXPECT_NEAR(bfoot[2], 0.7 - 0.39 * l, 1e-12);
    EXPECT_NEAR(ffoot[0], 0.5 - 0.01 * l, 1e-12);
    EXPECT_NEAR(ffoot[2], 0.7 - 0.42 * l, 1e-12);
    const int g = Id(*m, mjOBJ_GEOM, "bfoot");
    const double lowest = d->geom_xpos[3 * g + 2] -
                          m->geom_size[3 * g + 1] * std::abs(d->geom_xmat[9 * g + 8]) -
                          m->geom_size[3 * g];
    EXPECT_NEAR(lowest, 0.7 - (0.487 + 0.094 * std::cos(15 * kDeg)) * l - 0.046, 1e-12);
  }
  ASSERT_OK_AND_ASSIGN(MjModelPtr m, env->BuildModel(Ctx(1.0, 1)));
  MjDataPtr d = MakeData(*m);
  mj_kinematics(m.get(), d.get());
  const int g = Id(*m, mjOBJ_GEOM, "bfoot");
  EXPECT_NEAR(d->geom_xpos[3 * g + 2] - 0.094 * std::cos(15 * kDeg) - 0.046, 0.0762, 1e-4);
}

TEST(CheetahTest, ObservationIsPositionWithoutRootxThenVelocity) {
  auto env = MakeEnv();
  ASSERT_OK_AND_ASSIGN(TimeStep t, env->Reset(3));
  for (int step = 0; step < 3; ++step) {
    const mjData& d = env->data();
    ASSERT_EQ(t.observation.size(), 17u);
    for (int i = 0; i < 8; ++i) EXPECT_EQ(t.observation[i], d.qpos[1 + i]) << i;
    for (int i = 0; i < 9; ++i) EXPECT_EQ(t.observation[8 + i], d.qvel[i]) << i;
    ASSERT_OK_AND_ASSIGN(t, env->Step({1.0, -1.0, 0.5, -0.5, 1.0, -1.0}));
  }
  // translation invariance: rootx is not observed
  EXPECT_NE(env->data().qpos[0], 0.0);
}

// The run reward is clip(v / 10, 0, 1) of the centre of mass's forward speed v. A cheetah at
// rest scores 0; one moving as a rigid body at v scores v / 10 up to 1. In the air and in the
// reference pose, gravity accelerates every body straight down (the springs are at rest and
// nothing turns), so the speed after the step is still exactly v.
TEST(CheetahTest, RewardIsTheForwardSpeedOverTheRunSpeedClipped) {
  for (double l : {1.0, 1.4, 0.5}) {
    SCOPED_TRACE(l);
    auto env = MakeEnv();
    ASSERT_THAT(env->SetContext(Ctx(l, 1)), IsOk());
    ASSERT_THAT(env->Reset(0), IsOk());
    const int sensor = Id(env->model(), mjOBJ_SENSOR, "torso_subtreelinvel");
    for (const auto& [speed, reward] : std::vector<std::pair<double, double>>{{0.0, 0.0},
                                                                              {5.0, 0.5},
                                                                              {2.5, 0.25},
                                                                              {9.0, 0.9},
                                                                              {10.0, 1.0},
                                                                              {12.0, 1.0},
                                                                              {-4.0, 0.0}}) {
      PlaceInTheAir(*env, speed);
      ASSERT_OK_AND_ASSIGN(TimeStep t, env->Step(kZeroAction));
      EXPECT_NEAR(env->data().sensordata[env->model().sensor_adr[sensor]], speed, 1e-12);
      EXPECT_NEAR(t.reward, reward, 1e-12) << "speed " << speed;
      EXPECT_NEAR(t.observation[8], speed, 1e-12);         // rootx velocity
      EXPECT_NEAR(t.observation[9], -9.81 * 0.01, 1e-12);  // falling after one step
    }
  }
}

// A cheetah standing on the floor after the reset's settling, given no control, stays nearly
// still: its reward is clip(v / 10, 0, 1) of its small forward drift (dm_control computes
// 1 - (10 - v) / 10, equal to v / 10 up to rounding).
TEST(CheetahTest, AStandingCheetahScoresAlmostNothing) {
  auto env = MakeEnv();
  const int sensor = Id(env->context_model(), mjOBJ_SENSOR, "torso_subtreelinvel");
  for (uint64_t seed = 0; seed < 5; ++seed) {
    ASSERT_THAT(env->Reset(seed), IsOk());
    double total = 0;
    for (int i = 0; i < 100; ++i) {
      ASSERT_OK_AND_ASSIGN(TimeStep t, env->Step(kZeroAction));
      const double v = env->data().sensordata[env->model().sensor_adr[sensor]];
      EXPECT_NEAR(t.reward, std::clamp(v / 10, 0.0, 1.0), 1e-15);
      total += t.reward;
    }
    EXPECT_LT(total, 0.1) << "seed " << seed;  // 100 steps of at most 0.1 m/s
  }
}

TEST(CheetahTest, RewardMatchesTheSpeedInRandomPlay) {
  auto env = MakeEnv();
  const int sensor = Id(env->context_model(), mjOBJ_SENSOR, "torso_subtreelinvel");
  Rng rng(5);
  double max_reward = 0;
  ASSERT_OK_AND_ASSIGN(TimeStep t, env->Reset(1));
  while (!t.last()) {
    std::vector<double> action(6);
    for (double& a : action) a = rng.Uniform(-1, 1);
    ASSERT_OK_AND_ASSIGN(t, env->Step(action));
    const double v = env->data().sensordata[env->model().sensor_adr[sensor]];
    ASSERT_NEAR(t.reward, std::clamp(v / 10, 0.0, 1.0), 1e-15);
    max_reward = std::max(max_reward, t.reward);
  }
  EXPECT_GT(max_reward, 0.0);
}

// The reset follows dm_control's sequence: a forward pass at the reference pose, the six leg
// angles drawn in joint order, then 200 steps whose first integrates from that forward pass
// (mj_step2), the clock back to 0 and a forward pass. Replayed here by hand from the same
// generator; drawing after the forward pass matters (forwarding the drawn pose first gives
// another start).
TEST(CheetahTest, ResetIsDmControlsDrawAndSettle) {
  auto env = MakeEnv();
  ASSERT_THAT(env->SetContext(Ctx(1.2, 1)), IsOk());
  for (uint64_t seed : {0u, 7u}) {
    SCOPED_TRACE(seed);
    ASSERT_OK_AND_ASSIGN(TimeStep t, env->Reset(seed));
    const mjModel& m = env->model();
    auto replay = [&](bool forward_the_drawn_pose) {
      MjDataPtr d = MakeData(m);
      mj_forward(&m, d.get());
      Rng rng(seed);
      for (int j = 3; j < 9; ++j)
        d->qpos[j] = rng.Uniform(m.jnt_range[2 * j], m.jnt_range[2 * j + 1]);
      if (forward_the_drawn_pose) mj_forward(&m, d.get());
      mj_step2(&m, d.get());
      for (int i = 1; i < 200; ++i) mj_step(&m, d.get());
      mj_step1(&m, d.get());
      d->time = 0;
      mj_forward(&m, d.get());
      return std::vector<double>(d->qpos, d->qpos + 9);
    };
    EXPECT_EQ(std::vector<double>(env->data().qpos, env->data().qpos + 9), replay(false));
    EXPECT_NE(replay(true), replay(false));
    EXPECT_EQ(env->data().time, 0.0);
  }
}

// After settling the cheetah rests on the floor: it touches it, nothing penetrates it far, the
// torso is above it, and it has slowed down (at L = 1.6, which starts 0.27 m inside the floor,
// some starts still rock at up to 2 m/s or rad/s after the 2 s).
TEST(CheetahTest, ResetLeavesTheCheetahSettledOnTheFloor) {
  auto env = MakeEnv();
  const int ground = Id(env->context_model(), mjOBJ_GEOM, "ground");
  for (double l : {0.4, 1.0, 1.6}) {
    ASSERT_THAT(env->SetContext(Ctx(l, 1)), IsOk());
    double max_speed = 0, min_dist = 0;
    for (uint64_t seed = 0; seed < 10; ++seed) {
      SCOPED_TRACE(absl::StrCat("length ", l, " seed ", seed));
      ASSERT_OK_AND_ASSIGN(TimeStep t, env->Reset(seed));
      const mjData& d = env->data();
      EXPECT_EQ(d.time, 0.0);
      EXPECT_GT(d.xpos[3 * Id(env->model(), mjOBJ_BODY, "torso") + 2], 0.0);
      double speed = 0;
      for (int i = 0; i < 9; ++i) speed = std::max(speed, std::abs(d.qvel[i]));
      EXPECT_LT(speed, 3.0);
      max_speed = std::max(max_speed, speed);
      int floor_contacts = 0;
      for (int c = 0; c < d.ncon; ++c) {
        min_dist = std::min(min_dist, d.contact[c].dist);
        if (d.contact[c].geom1 == ground || d.contact[c].geom2 == ground) ++floor_contacts;
      }
      EXPECT_GT(floor_contacts, 0);
    }
    EXPECT_GT(min_dist, -0.02);
    std::printf("length %.1f: after settling, max |qvel| %.3g, deepest contact %.3g m\n", l,
                max_speed, min_dist);
  }
}

TEST(CheetahTest, ActionFactorMinusOneFlipsTheControl) {
  auto plus = MakeEnv();
  auto minus = MakeEnv();
  ASSERT_THAT(minus->SetContext(Ctx(1.0, -1)), IsOk());
  const std::vector<double> action = {0.3, -0.7, 1.0, -1.0, 0.25, 0.0};
  ASSERT_THAT(minus->Reset(2), IsOk());
  ASSERT_THAT(minus->Step(action), IsOk());
  ASSERT_THAT(plus->Reset(2), IsOk());
  ASSERT_THAT(plus->Step(action), IsOk());
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(minus->data().ctrl[i], -action[i]) << i;
    EXPECT_EQ(plus->data().ctrl[i], action[i]) << i;
  }
  std::vector<double> negated = action;
  for (double& a : negated) a = -a;
  // exactly the dynamics of the negated action
  EXPECT_EQ(Rollout(*minus, 8, 200, {action, kZeroAction}),
            Rollout(*plus, 8, 200, {negated, kZeroAction}));
  // and not those of the same action
  EXPECT_NE(Rollout(*minus, 8, 10, {action}), Rollout(*plus, 8, 10, {action}));
}

TEST(CheetahTest, SameSeedSameEpisodeAndTruncation) {
  auto a = MakeEnv();
  auto b = MakeEnv();
  ASSERT_THAT(a->SetContext(Ctx(0.8163, 1)), IsOk());
  ASSERT_THAT(b->SetContext(Ctx(0.8163, 1)), IsOk());
  ASSERT_OK_AND_ASSIGN(TimeStep ta, a->Reset(21));
  ASSERT_OK_AND_ASSIGN(TimeStep tb, b->Reset(21));
  EXPECT_EQ(ta.observation, tb.observation);
  Rng ra(4), rb(4);
  int steps = 0;
  double ret = 0;
  while (!ta.last()) {
    std::vector<double> action_a(6), action_b(6);
    for (double& x : action_a) x = ra.Uniform(-1, 1);
    for (double& x : action_b) x = rb.Uniform(-1, 1);
    ASSERT_OK_AND_ASSIGN(ta, a->Step(action_a));
    ASSERT_OK_AND_ASSIGN(tb, b->Step(action_b));
    ASSERT_EQ(ta.observation, tb.observation);
    ASSERT_EQ(ta.reward, tb.reward);
    EXPECT_FALSE(ta.terminated);
    EXPECT_GE(ta.reward, 0.0);
    EXPECT_LE(ta.reward, 1.0);
    ret += ta.reward;
    ++steps;
  }
  EXPECT_EQ(steps, 1000);
  EXPECT_TRUE(ta.truncated);
  EXPECT_EQ(ta.discount, 1.0);
  std::printf("random play, length 0.8163: return %.2f\n", ret);
  EXPECT_THAT(a->Step(kZeroAction), StatusIs(absl::StatusCode::kFailedPrecondition, _));
  // a new seed gives another start, the old seed the same one again
  ASSERT_OK_AND_ASSIGN(tb, b->Reset(22));
  ASSERT_OK_AND_ASSIGN(ta, a->Reset(21));
  EXPECT_NE(ta.observation, tb.observation);
  ASSERT_OK_AND_ASSIGN(tb, b->Reset(21));
  EXPECT_EQ(ta.observation, tb.observation);
}

TEST(CheetahTest, OutOfRangeContextsAreRejectedBeforeAnyStepAndThePreviousKept) {
  auto env = MakeEnv();
  ASSERT_THAT(env->SetContext(Ctx(1.2, -1)), IsOk());
  for (double length :
       {0.0, 0.09, 2.01, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    EXPECT_THAT(env->SetContext(Ctx(length, 1)),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         AllOf(HasSubstr("length"), HasSubstr("cheetah_run"))))
        << length;
  }
  EXPECT_THAT(env->SetContext(Ctx(1.0, 0.5)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("action_factor=0.5")));
  EXPECT_THAT(env->SetContext(Context{{{"mass", 1.0}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("mass")));
  EXPECT_EQ(env->context().Get("length", 0), 1.2);
  EXPECT_EQ(env->context().Get("action_factor", 0), -1.0);
  // the domain's ends are accepted
  EXPECT_THAT(env->SetContext(Ctx(CheetahEnv::kMinLength, 1)), IsOk());
  EXPECT_THAT(env->SetContext(Ctx(CheetahEnv::kMaxLength, 1)), IsOk());
}

TEST(CheetahTest, MjcfWithoutTheScaledAttributesOrTheSensorIsRejected) {
  ASSERT_OK_AND_ASSIGN(std::string xml, ReadRunfile(CheetahEnv::kRunfile));
  std::string no_pos = xml;
  const std::string bfoot = "<body name=\"bfoot\" pos=\"-0.28 0 -0.14\">";
  ASSERT_NE(no_pos.find(bfoot), std::string::npos);
  no_pos.replace(no_pos.find(bfoot), bfoot.size(), "<body name=\"bfoot\">");
  EXPECT_THAT(CheetahEnv::Create(no_pos),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("bfoot")));
  std::string no_sensor = xml;
  const std::string sensor = "<subtreelinvel name=\"torso_subtreelinvel\" body=\"torso\"/>";
  ASSERT_NE(no_sensor.find(sensor), std::string::npos);
  no_sensor.replace(no_sensor.find(sensor), sensor.size(), "");
  EXPECT_THAT(CheetahEnv::Create(no_sensor),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("torso_subtreelinvel")));
}

// A length inside the domain whose scaled MJCF does not compile is an InvalidArgument from
// SetContext naming the length, with MuJoCo's message, and the previous context stays. With the
// shipped MJCF no length in the domain fails: every scaled number is a positive multiple of a
// positive one. A variant whose back foot capsule is as short as a double allows (half-length
// 4.9e-324 m) takes the path: below L = 0.6 its scaled half-length rounds to 0, and MuJoCo
// refuses sizes that are not positive.
TEST(CheetahTest, ALengthWhoseModelDoesNotCompileIsAnErrorNamingIt) {
  ASSERT_OK_AND_ASSIGN(std::string xml, ReadRunfile(CheetahEnv::kRunfile));
  const std::string foot = "size=\"0.046 0.094\"";
  ASSERT_NE(xml.find(foot), std::string::npos);
  xml.replace(xml.find(foot), foot.size(), "size=\"0.046 4.9406564584124654e-324\"");
  auto env = MakeEnv(xml);
  ASSERT_THAT(env->SetContext(Ctx(0.8, -1)), IsOk());
  EXPECT_THAT(env->SetContext(Ctx(0.4, 1)),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       AllOf(HasSubstr("length=0.4"), HasSubstr("cheetah_run"),
                             HasSubstr("does not compile"), HasSubstr("sizes must be positive"))));
  EXPECT_EQ(env->context().Get("length", 0), 0.8);  // the previous context stays
  EXPECT_EQ(env->context().Get("action_factor", 0), -1.0);
  EXPECT_THAT(env->Reset(0), IsOk());
  EXPECT_THAT(env->Step(kZeroAction), IsOk());
}

TEST(CheetahTest, ContextTakesEffectAtTheNextReset) {
  auto env = MakeEnv();
  ASSERT_THAT(env->Reset(0), IsOk());
  ASSERT_THAT(env->SetContext(Ctx(1.5, 1)), IsOk());
  const int bshin = Id(env->model(), mjOBJ_BODY, "bshin");
  EXPECT_NEAR(env->model().body_pos[3 * bshin], 0.16, 1e-15);  // running episode: old legs
  ASSERT_THAT(env->Reset(0), IsOk());
  EXPECT_NEAR(env->model().body_pos[3 * bshin], 0.24, 1e-15);
}

// Resets and bang-bang play for whole episodes at both ends of the length domain, with both
// action factors: the simulation stays healthy (no MuJoCo bad-state warning, finite
// observations), starting inside the floor at the long end included.
TEST(CheetahTest, EpisodesAtTheEndsOfTheLengthDomainStayHealthy) {
  auto env = MakeEnv();
  Rng rng(9);
  for (double length : {CheetahEnv::kMinLength, CheetahEnv::kMaxLength}) {
    for (double factor : {-1.0, 1.0}) {
      ASSERT_THAT(env->SetContext(Ctx(length, factor)), IsOk());
      for (uint64_t seed = 0; seed < 20; ++seed) ASSERT_THAT(env->Reset(seed), IsOk()) << seed;
      ASSERT_OK_AND_ASSIGN(TimeStep t, env->Reset(5));
      double max_speed = 0, ret = 0;
      while (!t.last()) {
        std::vector<double> action(6);
        for (double& a : action) a = rng.Bernoulli(0.5) ? 1.0 : -1.0;
        ASSERT_OK_AND_ASSIGN(t, env->Step(action));
        for (double v : t.observation) ASSERT_TRUE(std::isfinite(v));
        for (int i = 8; i < 17; ++i) max_speed = std::max(max_speed, std::abs(t.observation[i]));
        ret += t.reward;
      }
      std::printf("length %.1f, action factor %+.0f: max speed %.1f, return %.1f\n", length, factor,
                  max_speed, ret);
    }
  }
}

}  // namespace
}  // namespace ctxrl::envs::mujoco
