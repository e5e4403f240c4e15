#include "envs/mujoco/cartpole.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "base/check.h"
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
constexpr double kGravity = 9.81;  // MuJoCo's default

std::unique_ptr<CartpoleEnv> MakeEnv(const std::string& xml_override = "") {
  std::string xml = xml_override;
  if (xml.empty()) {
    absl::StatusOr<std::string> read = ReadRunfile(CartpoleEnv::kRunfile);
    CTXRL_CHECK(read.ok()) << read.status().ToString();
    xml = *read;
  }
  absl::StatusOr<std::unique_ptr<CartpoleEnv>> env = CartpoleEnv::Create(xml);
  CTXRL_CHECK(env.ok()) << env.status().ToString();
  return *std::move(env);
}

Context Ctx(double length, double action_factor) {
  return Context{{{"length", length}, {"action_factor", action_factor}}};
}

std::vector<std::vector<double>> Rollout(Env& env, uint64_t seed, int steps,
                                         const std::vector<double>& actions) {
  std::vector<std::vector<double>> observations;
  absl::StatusOr<TimeStep> t = env.Reset(seed);
  CTXRL_CHECK(t.ok()) << t.status().ToString();
  observations.push_back(t->observation);
  for (int i = 0; i < steps; ++i) {
    t = env.Step({actions[static_cast<size_t>(i) % actions.size()]});
    CTXRL_CHECK(t.ok()) << t.status().ToString();
    observations.push_back(t->observation);
  }
  return observations;
}

TEST(CartpoleTest, IsRegisteredWithTheSpecOfTheNotes) {
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Env> env, ::ctxrl::envs::MakeEnv("cartpole"));
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.name, "cartpole");
  EXPECT_EQ(spec.observation.dim, 5);
  EXPECT_EQ(spec.action.dim, 1);
  EXPECT_EQ(spec.action.minimum, std::vector<double>{-1.0});
  EXPECT_EQ(spec.action.maximum, std::vector<double>{1.0});
  EXPECT_EQ(spec.max_episode_steps, 1000);
  ASSERT_EQ(spec.context_parameters.size(), 2u);
  EXPECT_EQ(spec.context_parameters[0].name, "length");
  EXPECT_EQ(spec.context_parameters[0].default_value, 0.5);
  EXPECT_EQ(spec.context_parameters[1].name, "action_factor");
}

TEST(CartpoleTest, PhysicsConstantsOfTheModel) {
  auto env = MakeEnv();
  const mjModel& m = env->context_model();
  EXPECT_DOUBLE_EQ(m.opt.timestep, 0.01);
  EXPECT_EQ(m.opt.integrator, mjINT_RK4);
  EXPECT_TRUE(m.opt.disableflags & mjDSBL_CONTACT);
  EXPECT_EQ(env->substeps(), 1);
  EXPECT_DOUBLE_EQ(m.actuator_gear[0], 10.0);
  const int pole = mj_name2id(&m, mjOBJ_BODY, "pole_1");
  const int cart = mj_name2id(&m, mjOBJ_BODY, "cart");
  EXPECT_DOUBLE_EQ(m.body_mass[cart], 1.0);
  EXPECT_DOUBLE_EQ(m.body_mass[pole], 0.1);
  EXPECT_DOUBLE_EQ(m.jnt_range[0], -1.8);
  EXPECT_DOUBLE_EQ(m.jnt_range[1], 1.8);
  EXPECT_DOUBLE_EQ(m.dof_damping[0], 5e-4);
  EXPECT_DOUBLE_EQ(m.dof_damping[1], 2e-6);
}

TEST(CartpoleTest, ObservationIsCartPositionPoleCosSinAndVelocities) {
  auto env = MakeEnv();
  ASSERT_OK_AND_ASSIGN(TimeStep t, env->Reset(3));
  EXPECT_EQ(t.type, StepType::kFirst);
  ASSERT_OK_AND_ASSIGN(t, env->Step({0.7}));
  const mjData& d = env->data();
  ASSERT_EQ(t.observation.size(), 5u);
  EXPECT_EQ(t.observation[0], d.qpos[0]);
  EXPECT_NEAR(t.observation[1], std::cos(d.qpos[1]), 1e-12);
  EXPECT_NEAR(t.observation[2], std::sin(d.qpos[1]), 1e-12);
  EXPECT_EQ(t.observation[3], d.qvel[0]);
  EXPECT_EQ(t.observation[4], d.qvel[1]);
  // dm_control reads cos and sin off the pole's rotation matrix: the same numbers
  mj_kinematics(&env->model(), &env->mutable_data());
  const int pole = mj_name2id(&env->model(), mjOBJ_BODY, "pole_1");
  EXPECT_NEAR(t.observation[1], d.xmat[9 * pole + 8], 1e-12);  // zz
  EXPECT_NEAR(t.observation[2], d.xmat[9 * pole + 2], 1e-12);  // xz
  EXPECT_GT(std::abs(t.observation[2]), 1e-4);                 // a tilt, so the sign is checked
}

TEST(CartpoleTest, InitialStateFollowsTheBalanceDistribution) {
  auto env = MakeEnv();
  double min_x = 1, max_x = -1, min_angle = 1, max_angle = -1;
  for (uint64_t seed = 0; seed < 300; ++seed) {
    ASSERT_OK_AND_ASSIGN(TimeStep t, env->Reset(seed));
    const mjData& d = env->data();
    min_x = std::min(min_x, d.qpos[0]);
    max_x = std::max(max_x, d.qpos[0]);
    min_angle = std::min(min_angle, d.qpos[1]);
    max_angle = std::max(max_angle, d.qpos[1]);
    EXPECT_LT(std::abs(d.qvel[0]), 0.06);  // 0.01 N(0, 1): 6 sigma
    EXPECT_LT(std::abs(d.qvel[1]), 0.06);
  }
  EXPECT_GE(min_x, -0.1);
  EXPECT_LE(max_x, 0.1);
  EXPECT_LT(min_x, -0.09);
  EXPECT_GT(max_x, 0.09);
  EXPECT_GE(min_angle, -0.034);
  EXPECT_LE(max_angle, 0.034);
  EXPECT_LT(min_angle, -0.03);
  EXPECT_GT(max_angle, 0.03);
}

TEST(CartpoleTest, RewardIsTheProductOfTheFourSmoothTerms) {
  auto env = MakeEnv();
  ASSERT_OK_AND_ASSIGN(TimeStep t, env->Reset(5));
  const double u = 0.6;
  ASSERT_OK_AND_ASSIGN(t, env->Step({u}));
  const std::vector<double>& o = t.observation;
  // written out from dm_control's definitions (gaussian tolerance = 0.1^(d^2))
  const double upright = (o[1] + 1) / 2;
  const double centered = (1 + std::pow(0.1, (o[0] / 2) * (o[0] / 2))) / 2;
  const double small_control = (4 + (1 - u * u)) / 5;
  const double small_velocity = (1 + std::pow(0.1, (o[4] / 5) * (o[4] / 5))) / 2;
  EXPECT_NEAR(t.reward, upright * centered * small_control * small_velocity, 1e-12);
  EXPECT_GT(t.reward, 0.9 * 0.93);  // nearly upright and centred, control 0.6
}

TEST(CartpoleTest, EpisodeIsTruncatedAfter1000StepsNeverTerminated) {
  auto env = MakeEnv();
  ASSERT_OK_AND_ASSIGN(TimeStep t, env->Reset(1));
  for (int i = 1; i <= 1000; ++i) {
    ASSERT_OK_AND_ASSIGN(t, env->Step({i % 2 == 0 ? 1.0 : -1.0}));
    EXPECT_FALSE(t.terminated);
    EXPECT_EQ(t.discount, 1.0);
    if (i < 1000) {
      ASSERT_EQ(t.type, StepType::kMid) << "step " << i;
      EXPECT_FALSE(t.truncated);
    }
  }
  EXPECT_EQ(t.type, StepType::kLast);
  EXPECT_TRUE(t.truncated);
  EXPECT_THAT(env->Step({0.0}),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("after the last step")));
  EXPECT_THAT(env->Reset(2), IsOk());
  EXPECT_THAT(env->Step({0.0}), IsOk());
}

TEST(CartpoleTest, BadCallsAreErrors) {
  auto env = MakeEnv();
  EXPECT_THAT(env->Step({0.0}),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("before Reset")));
  ASSERT_THAT(env->Reset(0), IsOk());
  EXPECT_THAT(env->Step({std::nan("")}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("not finite")));
  EXPECT_THAT(env->Step({std::numeric_limits<double>::infinity()}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("not finite")));
  EXPECT_THAT(env->Step({0.0, 0.0}), StatusIs(absl::StatusCode::kInvalidArgument, _));
  EXPECT_THAT(env->Step({}), StatusIs(absl::StatusCode::kInvalidArgument, _));
}

TEST(CartpoleTest, OutOfBoundsActionsAreClipped) {
  auto a = MakeEnv();
  auto b = MakeEnv();
  EXPECT_EQ(Rollout(*a, 4, 50, {7.0, -3.0}), Rollout(*b, 4, 50, {1.0, -1.0}));
  EXPECT_EQ(a->data().ctrl[0], -1.0);
}

TEST(CartpoleTest, InvalidContextsAreRejectedAndThePreviousKept) {
  auto env = MakeEnv();
  ASSERT_THAT(env->SetContext(Ctx(0.7, -1)), IsOk());
  EXPECT_THAT(env->SetContext(Context{{{"mass", 1.0}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("mass")));
  EXPECT_THAT(env->SetContext(Ctx(0.0, 1)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("length")));
  EXPECT_THAT(env->SetContext(Ctx(-0.5, 1)), StatusIs(absl::StatusCode::kInvalidArgument, _));
  EXPECT_THAT(env->SetContext(Ctx(0.5, 0.5)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("action_factor")));
  EXPECT_THAT(env->SetContext(Ctx(std::nan(""), 1)),
              StatusIs(absl::StatusCode::kInvalidArgument, _));
  EXPECT_EQ(env->context().Get("length", 0), 0.7);
  EXPECT_EQ(env->context().Get("action_factor", 0), -1.0);
}

TEST(CartpoleTest, PartialContextTakesDefaultsAndUnchangedContextKeepsTheModel) {
  auto env = MakeEnv();
  ASSERT_THAT(env->SetContext(Context{{{"action_factor", -1.0}}}), IsOk());
  EXPECT_EQ(env->context().Get("length", 0), 0.5);
  const mjModel* before = &env->context_model();
  ASSERT_THAT(env->SetContext(Context{{{"action_factor", -1.0}, {"length", 0.5}}}), IsOk());
  EXPECT_EQ(&env->context_model(), before);
  ASSERT_THAT(env->SetContext(Ctx(0.6, -1)), IsOk());
  EXPECT_NE(&env->context_model(), before);
}

TEST(CartpoleTest, SameSeedSameTrajectoryDifferentSeedDifferentStart) {
  auto a = MakeEnv();
  auto b = MakeEnv();
  const std::vector<double> actions = {0.3, -0.8, 1.0, 0.0, -0.2};
  EXPECT_EQ(Rollout(*a, 11, 200, actions), Rollout(*b, 11, 200, actions));
  EXPECT_NE(Rollout(*a, 11, 0, actions), Rollout(*b, 12, 0, actions));
}

TEST(CartpoleTest, ContextTakesEffectAtTheNextReset) {
  auto env = MakeEnv();
  ASSERT_THAT(env->Reset(0), IsOk());
  ASSERT_THAT(env->SetContext(Ctx(1.5, 1)), IsOk());
  const int pole = mj_name2id(&env->model(), mjOBJ_BODY, "pole_1");
  EXPECT_NEAR(env->model().body_ipos[3 * pole + 2], 0.5, 1e-9);  // running episode: old pole
  ASSERT_THAT(env->Reset(0), IsOk());
  EXPECT_NEAR(env->model().body_ipos[3 * pole + 2], 1.5, 1e-9);
}

// A capsule's transverse inertia about its centre of mass: a cylinder (half-length h, radius
// r) plus two hemispheres (centroids 3r/8 beyond the ends), mass shared by volume.
double CapsuleTransverseInertia(double mass, double radius, double half_length) {
  const double r = radius, h = half_length;
  const double v_cylinder = kPi * r * r * 2 * h, v_sphere = 4.0 / 3.0 * kPi * r * r * r;
  const double m_cylinder = mass * v_cylinder / (v_cylinder + v_sphere);
  const double m_sphere = mass - m_cylinder;
  return m_cylinder * (r * r / 4 + h * h / 3) + m_sphere * (2 * r * r / 5 + h * h + 3 * h * r / 4);
}

// The pole's mass stays 0.1 kg while its centre of mass (at `length` above the hinge) and its
// inertia follow the geometry (the capsule from 0 to 2 * length, radius 0.045 m).
TEST(CartpolePhysicsTest, LengthChangesGeometryAndInertiaAtConstantMass) {
  auto env = MakeEnv();
  for (double length : {0.1, 0.3, 0.5, 0.85, 2.0}) {
    ASSERT_OK_AND_ASSIGN(MjModelPtr m, env->BuildModel(Ctx(length, 1)));
    const int pole = mj_name2id(m.get(), mjOBJ_BODY, "pole_1");
    EXPECT_NEAR(m->body_mass[pole], 0.1, 1e-12) << length;
    EXPECT_NEAR(m->body_ipos[3 * pole + 2], length, 1e-9) << length;
    const double expected = CapsuleTransverseInertia(0.1, 0.045, length);
    EXPECT_NEAR(m->body_inertia[3 * pole] / expected, 1.0, 1e-6) << length;
    EXPECT_NEAR(m->body_inertia[3 * pole + 1] / expected, 1.0, 1e-6) << length;
  }
}

// Hanging down with zero action, the pole on its free cart is a compound pendulum. Linearised
// (Lagrange; cart mass M, pole mass m, centre of mass l = L below the hinge, inertia about the
// hinge I_o = I_c + m l^2):
//   omega^2 = m g l / (I_o - m^2 l^2 / (M + m)).
// For a thin rod (I_o = m (2L)^2 / 3) this is T = 2 pi sqrt(L (4/3 - m/(M+m)) / g) ~ sqrt(L).
double MeasuredPeriod(const mjModel& m, double tilt) {
  MjDataPtr d = MakeData(m);
  d->qpos[1] = kPi + tilt;
  double last_crossing = -1, first_crossing = -1;
  int crossings = 0;
  double previous = tilt;
  while (d->time < 20.0) {
    mj_step(&m, d.get());
    const double deviation = d->qpos[1] - kPi;
    if (previous < 0 && deviation >= 0) {  // upward zero crossing, interpolated
      const double t = d->time - m.opt.timestep * deviation / (deviation - previous);
      if (first_crossing < 0) first_crossing = t;
      last_crossing = t;
      ++crossings;
    }
    previous = deviation;
  }
  CTXRL_CHECK_GE(crossings, 2);
  return (last_crossing - first_crossing) / (crossings - 1);
}

TEST(CartpolePhysicsTest, SmallAnglePeriodGrowsAsTheSquareRootOfLength) {
  auto env = MakeEnv();
  constexpr double kPole = 0.1, kCart = 1.0;
  std::vector<double> periods;
  for (double length : {0.3, 0.85}) {
    ASSERT_OK_AND_ASSIGN(MjModelPtr m, env->BuildModel(Ctx(length, 1)));
    const double period = MeasuredPeriod(*m, 0.05);
    const double inertia = CapsuleTransverseInertia(kPole, 0.045, length) + kPole * length * length;
    const double omega2 =
        kPole * kGravity * length / (inertia - kPole * kPole * length * length / (kCart + kPole));
    EXPECT_NEAR(period, 2 * kPi / std::sqrt(omega2), 0.005) << "length " << length;
    periods.push_back(period);
  }
  // the thin-rod scaling holds roughly (the radius matters more for the short pole)
  EXPECT_NEAR(periods[1] / periods[0], std::sqrt(0.85 / 0.3), 0.05);
  EXPECT_GT(periods[1], 1.5 * periods[0]);
}

TEST(CartpolePhysicsTest, ActionFactorMinusOneMirrorsThePush) {
  auto plus = MakeEnv();
  auto minus = MakeEnv();
  ASSERT_THAT(minus->SetContext(Ctx(0.5, -1)), IsOk());
  // exactly the dynamics of the negated action
  EXPECT_EQ(Rollout(*minus, 8, 100, {0.4, -1.0, 0.9}), Rollout(*plus, 8, 100, {-0.4, 1.0, -0.9}));

  // a push of +1 for 0.2 s moves the cart by about +-(10 N / 1.1 kg) t^2 / 2 = 0.18 m
  const auto pushed_plus = Rollout(*plus, 8, 20, {1.0});
  const auto pushed_minus = Rollout(*minus, 8, 20, {1.0});
  const double dx_plus = pushed_plus.back()[0] - pushed_plus.front()[0];
  const double dx_minus = pushed_minus.back()[0] - pushed_minus.front()[0];
  EXPECT_NEAR(dx_plus, 0.5 * (10 / 1.1) * 0.2 * 0.2, 0.05);
  EXPECT_NEAR(dx_minus, -dx_plus, 0.01);
}

TEST(CartpoleFailureTest, DivergingSimulationIsAnInternalErrorThatEndsTheEpisode) {
  ASSERT_OK_AND_ASSIGN(std::string xml, ReadRunfile(CartpoleEnv::kRunfile));
  const std::string gear = "gear=\"10\"";
  ASSERT_NE(xml.find(gear), std::string::npos);
  xml.replace(xml.find(gear), gear.size(), "gear=\"1e30\"");
  auto env = MakeEnv(xml);
  ASSERT_THAT(env->Reset(0), IsOk());
  absl::StatusOr<TimeStep> t = env->Step({1.0});
  EXPECT_THAT(t, StatusIs(absl::StatusCode::kInternal, HasSubstr("cartpole at step 1")));
  EXPECT_THAT(env->Step({0.0}),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("simulation failed")));
  EXPECT_THAT(env->Reset(0), IsOk());  // a new episode starts cleanly
  EXPECT_THAT(env->Step({0.0}), IsOk());
}

TEST(CartpoleFailureTest, NanStateIsAnInternalError) {
  auto env = MakeEnv();
  ASSERT_THAT(env->Reset(0), IsOk());
  ASSERT_THAT(env->Step({0.2}), IsOk());
  env->mutable_data().qvel[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(env->Step({0.2}), StatusIs(absl::StatusCode::kInternal, HasSubstr("QVEL")));
}

}  // namespace
}  // namespace ctxrl::envs::mujoco
