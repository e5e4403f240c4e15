#include "envs/mujoco/reacher.h"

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
constexpr double kLink = 0.12;           // m: shoulder to wrist, wrist to finger, at L = 1
constexpr double kFingerRadius = 0.01;   // m
constexpr double kWristLimit = 160 * kPi / 180;

std::unique_ptr<ReacherEnv> MakeEnv(ReacherVariant variant, const std::string& xml_override = "") {
  std::string xml = xml_override;
  if (xml.empty()) {
    absl::StatusOr<std::string> read = ReadRunfile(ReacherEnv::kRunfile);
    CTXRL_CHECK(read.ok()) << read.status().ToString();
    xml = *read;
  }
  absl::StatusOr<std::unique_ptr<ReacherEnv>> env = ReacherEnv::Create(xml, variant);
  CTXRL_CHECK(env.ok()) << env.status().ToString();
  return *std::move(env);
}

Context Ctx(double length, double action_factor) {
  return Context{{{"length", length}, {"action_factor", action_factor}}};
}

struct Xy {
  double x, y;
};

// The finger's centre in the plane, by hand: the hand body sits 0.12 L along the arm's x axis
// (rotated by the shoulder angle), the finger 0.12 L along the hand's (rotated by both).
Xy FingerByHand(double length, double shoulder, double wrist) {
  const double link = kLink * length;
  return {link * (std::cos(shoulder) + std::cos(shoulder + wrist)),
          link * (std::sin(shoulder) + std::sin(shoulder + wrist))};
}

// Puts the arm at rest at (shoulder, wrist) and the target at `target`, recomputing the derived
// quantities, as a Reset would.
void Place(ReacherEnv& env, double shoulder, double wrist, Xy target) {
  mjData& d = env.mutable_data();
  d.qpos[0] = shoulder;
  d.qpos[1] = wrist;
  d.qvel[0] = d.qvel[1] = 0.0;
  const int mocap = env.model().body_mocapid[Id(env.model(), mjOBJ_BODY, "target")];
  d.mocap_pos[3 * mocap + 0] = target.x;
  d.mocap_pos[3 * mocap + 1] = target.y;
  mj_forward(&env.model(), &d);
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

// The mass of a capsule of radius r and half-length h (or a sphere, h = 0) at density 1000.
double CapsuleMass(double r, double h) {
  return 1000 * kPi * r * r * (2 * h + 4 * r / 3);
}

TEST(ReacherTest, BothVariantsAreRegisteredWithTheirSpec) {
  for (const char* name : {"reacher_easy", "reacher_hard"}) {
    ASSERT_OK_AND_ASSIGN(std::unique_ptr<Env> env, ::ctxrl::envs::MakeEnv(name));
    const EnvSpec& spec = env->spec();
    EXPECT_EQ(spec.name, name);
    EXPECT_EQ(spec.observation.dim, 6);
    EXPECT_EQ(spec.action.dim, 2);
    EXPECT_EQ(spec.action.minimum, (std::vector<double>{-1.0, -1.0}));
    EXPECT_EQ(spec.action.maximum, (std::vector<double>{1.0, 1.0}));
    EXPECT_EQ(spec.max_episode_steps, 1000);
    ASSERT_EQ(spec.context_parameters.size(), 2u);
    EXPECT_EQ(spec.context_parameters[0].name, "length");
    EXPECT_EQ(spec.context_parameters[0].default_value, 1.0);
    EXPECT_EQ(spec.context_parameters[0].min_value, 0.1);
    EXPECT_EQ(spec.context_parameters[0].max_value, 2.0);
    EXPECT_EQ(spec.context_parameters[1].name, "action_factor");
    EXPECT_EQ(spec.context_parameters[1].default_value, 1.0);
  }
}

TEST(ReacherTest, PhysicsConstantsOfTheModel) {
  for (ReacherVariant variant : {ReacherVariant::kEasy, ReacherVariant::kHard}) {
    auto env = MakeEnv(variant);
    const mjModel& m = env->context_model();
    EXPECT_DOUBLE_EQ(m.opt.timestep, 0.02);
    EXPECT_EQ(m.opt.integrator, mjINT_EULER);
    EXPECT_TRUE(m.opt.disableflags & mjDSBL_CONTACT);
    EXPECT_EQ(env->substeps(), 1);
    ASSERT_EQ(m.nu, 2);
    for (int a = 0; a < 2; ++a) {
      EXPECT_DOUBLE_EQ(m.actuator_gear[6 * a], 0.05);
      EXPECT_DOUBLE_EQ(m.actuator_ctrlrange[2 * a], -1.0);
      EXPECT_DOUBLE_EQ(m.actuator_ctrlrange[2 * a + 1], 1.0);
      EXPECT_DOUBLE_EQ(m.dof_damping[a], 0.01);
    }
    const int shoulder = Id(m, mjOBJ_JOINT, "shoulder");
    const int wrist = Id(m, mjOBJ_JOINT, "wrist");
    EXPECT_EQ(shoulder, 0);
    EXPECT_FALSE(m.jnt_limited[shoulder]);
    EXPECT_TRUE(m.jnt_limited[wrist]);
    EXPECT_NEAR(m.jnt_range[2 * wrist], -kWristLimit, 1e-12);
    EXPECT_NEAR(m.jnt_range[2 * wrist + 1], kWristLimit, 1e-12);
    EXPECT_DOUBLE_EQ(m.geom_size[3 * Id(m, mjOBJ_GEOM, "finger")], kFingerRadius);
    EXPECT_DOUBLE_EQ(m.geom_size[3 * Id(m, mjOBJ_GEOM, "target")],
                     variant == ReacherVariant::kEasy ? 0.05 : 0.015);
    EXPECT_GE(m.body_mocapid[Id(m, mjOBJ_BODY, "target")], 0);
  }
}

// The masses follow the scaled geometry at density 1000: arm a capsule of half-length 0.06 L,
// hand 0.05 L, finger a sphere, all of radius 0.01 (volume pi r^2 (2h + 4r/3)). The table is
// the published one, rounded to three significant digits, so it is checked to half a unit of
// its last digit, and the formula tightly.
TEST(ReacherTest, LengthScalesTheLinksAndTheMassesFollow) {
  struct Row {
    double length, arm, hand, finger;
  };
  auto env = MakeEnv(ReacherVariant::kEasy);
  for (const Row& row : {Row{1.0, .0419, .0356, .00419}, Row{0.4, .0193, .0168, .00419},
                         Row{1.6, .0645, .0545, .00419}}) {
    SCOPED_TRACE(row.length);
    const double l = row.length;
    ASSERT_OK_AND_ASSIGN(MjModelPtr m, env->BuildModel(Ctx(l, 1)));
    const int arm = Id(*m, mjOBJ_BODY, "arm"), hand = Id(*m, mjOBJ_BODY, "hand"),
              finger = Id(*m, mjOBJ_BODY, "finger");
    EXPECT_NEAR(m->body_mass[arm], row.arm, 5e-5);
    EXPECT_NEAR(m->body_mass[hand], row.hand, 5e-5);
    EXPECT_NEAR(m->body_mass[finger], row.finger, 5e-6);
    EXPECT_NEAR(m->body_mass[arm] / CapsuleMass(0.01, 0.06 * l), 1.0, 1e-9);
    EXPECT_NEAR(m->body_mass[hand] / CapsuleMass(0.01, 0.05 * l), 1.0, 1e-9);
    EXPECT_NEAR(m->body_mass[finger] / CapsuleMass(0.01, 0.0), 1.0, 1e-9);
    // positions: bodies along their parent's x, capsule centres at half their length
    EXPECT_NEAR(m->body_pos[3 * hand], 0.12 * l, 1e-15);
    EXPECT_NEAR(m->body_pos[3 * finger], 0.12 * l, 1e-15);
    EXPECT_NEAR(m->body_ipos[3 * arm], 0.06 * l, 1e-12);
    EXPECT_NEAR(m->body_ipos[3 * hand], 0.05 * l, 1e-12);
    EXPECT_NEAR(m->geom_size[3 * Id(*m, mjOBJ_GEOM, "arm") + 1], 0.06 * l, 1e-12);
    EXPECT_NEAR(m->geom_size[3 * Id(*m, mjOBJ_GEOM, "hand") + 1], 0.05 * l, 1e-12);
    // unscaled: radii, the target
    EXPECT_DOUBLE_EQ(m->geom_size[3 * Id(*m, mjOBJ_GEOM, "arm")], 0.01);
    EXPECT_DOUBLE_EQ(m->geom_size[3 * Id(*m, mjOBJ_GEOM, "hand")], 0.01);
    EXPECT_DOUBLE_EQ(m->geom_size[3 * Id(*m, mjOBJ_GEOM, "target")], 0.05);
    EXPECT_DOUBLE_EQ(m->body_pos[3 * Id(*m, mjOBJ_BODY, "target") + 2], 0.01);
  }
}

TEST(ReacherTest, ObservationIsJointAnglesFingerToTargetAndVelocities) {
  for (double length : {1.0, 1.3, 0.4}) {
    SCOPED_TRACE(length);
    auto env = MakeEnv(ReacherVariant::kEasy);
    ASSERT_THAT(env->SetContext(Ctx(length, 1)), IsOk());
    ASSERT_THAT(env->Reset(0), IsOk());
    const double shoulder = 0.7, wrist = -1.1;
    const Xy target = {-0.08, 0.13};
    Place(*env, shoulder, wrist, target);
    // at rest with no control the arm does not move (gravity is along the joint axes)
    ASSERT_OK_AND_ASSIGN(TimeStep t, env->Step({0.0, 0.0}));
    const Xy finger = FingerByHand(length, shoulder, wrist);
    ASSERT_EQ(t.observation.size(), 6u);
    EXPECT_NEAR(t.observation[0], shoulder, 1e-12);
    EXPECT_NEAR(t.observation[1], wrist, 1e-12);
    EXPECT_NEAR(t.observation[2], target.x - finger.x, 1e-12);
    EXPECT_NEAR(t.observation[3], target.y - finger.y, 1e-12);
    EXPECT_NEAR(t.observation[4], 0.0, 1e-12);
    EXPECT_NEAR(t.observation[5], 0.0, 1e-12);

    // a driven step: the observation is that of the state after the step
    ASSERT_OK_AND_ASSIGN(t, env->Step({1.0, -1.0}));
    const mjData& d = env->data();
    EXPECT_GT(std::abs(d.qvel[0]), 1e-3);  // the arm moved
    const Xy moved = FingerByHand(length, d.qpos[0], d.qpos[1]);
    EXPECT_EQ(t.observation[0], d.qpos[0]);
    EXPECT_EQ(t.observation[1], d.qpos[1]);
    EXPECT_NEAR(t.observation[2], target.x - moved.x, 1e-12);
    EXPECT_NEAR(t.observation[3], target.y - moved.y, 1e-12);
    EXPECT_EQ(t.observation[4], d.qvel[0]);
    EXPECT_EQ(t.observation[5], d.qvel[1]);
  }
}

// Reward 1 up to a finger-to-target distance of target radius + finger radius (0.06 easy,
// 0.025 hard), 0 beyond: the target is placed 0.1 mm inside and outside that distance from the
// finger, in a direction off the axes, at a pose and a length where the finger's position is
// worked out by hand.
TEST(ReacherTest, RewardIsOneExactlyWithinTheSumOfTheRadii) {
  for (ReacherVariant variant : {ReacherVariant::kEasy, ReacherVariant::kHard}) {
    const double radii = variant == ReacherVariant::kEasy ? 0.06 : 0.025;
    for (double length : {1.0, 0.6}) {
      SCOPED_TRACE(absl::StrCat(ReacherVariantName(variant), " length ", length));
      auto env = MakeEnv(variant);
      ASSERT_THAT(env->SetContext(Ctx(length, 1)), IsOk());
      ASSERT_THAT(env->Reset(1), IsOk());
      const double shoulder = 0.4, wrist = 0.9, direction = 2.0;  // rad
      const Xy finger = FingerByHand(length, shoulder, wrist);
      for (const auto& [distance, reward] :
           std::vector<std::pair<double, double>>{{radii - 1e-4, 1.0},
                                                  {radii + 1e-4, 0.0},
                                                  {0.0, 1.0},
                                                  {0.3, 0.0}}) {
        Place(*env, shoulder, wrist,
              {finger.x + distance * std::cos(direction), finger.y + distance * std::sin(direction)});
        ASSERT_OK_AND_ASSIGN(TimeStep t, env->Step({0.0, 0.0}));
        EXPECT_NEAR(std::hypot(t.observation[2], t.observation[3]), distance, 1e-12);
        EXPECT_EQ(t.reward, reward) << "distance " << distance;
      }
    }
  }
}

TEST(ReacherTest, RewardIsTheIndicatorOfTheObservedDistanceInRandomPlay) {
  for (ReacherVariant variant : {ReacherVariant::kEasy, ReacherVariant::kHard}) {
    const double radii = variant == ReacherVariant::kEasy ? 0.06 : 0.025;
    auto env = MakeEnv(variant);
    Rng rng(3);
    int hits = 0;
    for (uint64_t seed = 0; seed < 30; ++seed) {
      ASSERT_OK_AND_ASSIGN(TimeStep t, env->Reset(seed));
      for (int i = 0; i < ReacherEnv::kMaxEpisodeSteps; ++i) {
        ASSERT_OK_AND_ASSIGN(t, env->Step({rng.Uniform(-1, 1), rng.Uniform(-1, 1)}));
        const double distance = std::hypot(t.observation[2], t.observation[3]);
        if (std::abs(distance - radii) < 1e-9) continue;  // no tie at the boundary
        ASSERT_EQ(t.reward, distance <= radii ? 1.0 : 0.0) << "seed " << seed << " step " << i;
        if (t.reward > 0) ++hits;
      }
    }
    EXPECT_GT(hits, 0) << ReacherVariantName(variant);  // the indicator is not always 0
  }
}

TEST(ReacherTest, InitialStateFollowsTheResetDistribution) {
  auto env = MakeEnv(ReacherVariant::kHard);
  double min_shoulder = 10, max_shoulder = -10, min_wrist = 10, max_wrist = -10;
  double min_radius = 1, max_radius = 0;
  int quadrants[4] = {0, 0, 0, 0};
  const int target = Id(env->context_model(), mjOBJ_BODY, "target");
  for (uint64_t seed = 0; seed < 400; ++seed) {
    ASSERT_OK_AND_ASSIGN(TimeStep t, env->Reset(seed));
    const mjData& d = env->data();
    min_shoulder = std::min(min_shoulder, d.qpos[0]);
    max_shoulder = std::max(max_shoulder, d.qpos[0]);
    min_wrist = std::min(min_wrist, d.qpos[1]);
    max_wrist = std::max(max_wrist, d.qpos[1]);
    EXPECT_EQ(d.qvel[0], 0.0);
    EXPECT_EQ(d.qvel[1], 0.0);
    // the target geom is where the draw put the mocap body, at the published height
    const double* x = d.xpos + 3 * target;
    EXPECT_DOUBLE_EQ(x[2], 0.01);
    const double radius = std::hypot(x[0], x[1]);
    min_radius = std::min(min_radius, radius);
    max_radius = std::max(max_radius, radius);
    ++quadrants[(x[0] >= 0 ? 1 : 0) + (x[1] >= 0 ? 2 : 0)];
    // and the first observation sees it
    const Xy finger = FingerByHand(1.0, d.qpos[0], d.qpos[1]);
    EXPECT_NEAR(t.observation[2], x[0] - finger.x, 1e-12);
    EXPECT_NEAR(t.observation[3], x[1] - finger.y, 1e-12);
  }
  EXPECT_GE(min_shoulder, -kPi);
  EXPECT_LE(max_shoulder, kPi);
  EXPECT_LT(min_shoulder, -0.95 * kPi);
  EXPECT_GT(max_shoulder, 0.95 * kPi);
  EXPECT_GE(min_wrist, -kWristLimit);
  EXPECT_LE(max_wrist, kWristLimit);
  EXPECT_LT(min_wrist, -0.95 * kWristLimit);
  EXPECT_GT(max_wrist, 0.95 * kWristLimit);
  EXPECT_GE(min_radius, 0.05 - 1e-12);
  EXPECT_LE(max_radius, 0.20 + 1e-12);
  EXPECT_LT(min_radius, 0.06);
  EXPECT_GT(max_radius, 0.19);
  for (int q = 0; q < 4; ++q) EXPECT_GT(quadrants[q], 60) << "quadrant " << q;
}

TEST(ReacherTest, ActionFactorMinusOneFlipsTheControl) {
  auto plus = MakeEnv(ReacherVariant::kEasy);
  auto minus = MakeEnv(ReacherVariant::kEasy);
  ASSERT_THAT(minus->SetContext(Ctx(1.0, -1)), IsOk());
  ASSERT_THAT(minus->Reset(2), IsOk());
  ASSERT_THAT(minus->Step({0.3, -0.7}), IsOk());
  EXPECT_EQ(minus->data().ctrl[0], -0.3);
  EXPECT_EQ(minus->data().ctrl[1], 0.7);
  ASSERT_THAT(plus->Reset(2), IsOk());
  ASSERT_THAT(plus->Step({0.3, -0.7}), IsOk());
  EXPECT_EQ(plus->data().ctrl[0], 0.3);
  EXPECT_EQ(plus->data().ctrl[1], -0.7);
  // exactly the dynamics of the negated action
  EXPECT_EQ(Rollout(*minus, 8, 100, {{0.4, -1.0}, {0.9, 0.2}}),
            Rollout(*plus, 8, 100, {{-0.4, 1.0}, {-0.9, -0.2}}));
  // and not those of the same action
  EXPECT_NE(Rollout(*minus, 8, 10, {{1.0, 1.0}}), Rollout(*plus, 8, 10, {{1.0, 1.0}}));
}

TEST(ReacherTest, SameSeedSameEpisodeAndTruncation) {
  for (ReacherVariant variant : {ReacherVariant::kEasy, ReacherVariant::kHard}) {
    auto a = MakeEnv(variant);
    auto b = MakeEnv(variant);
    ASSERT_THAT(a->SetContext(Ctx(0.8163, 1)), IsOk());
    ASSERT_THAT(b->SetContext(Ctx(0.8163, 1)), IsOk());
    ASSERT_OK_AND_ASSIGN(TimeStep ta, a->Reset(21));
    ASSERT_OK_AND_ASSIGN(TimeStep tb, b->Reset(21));
    EXPECT_EQ(ta.observation, tb.observation);
    Rng ra(4), rb(4);
    int steps = 0;
    while (!ta.last()) {
      ASSERT_OK_AND_ASSIGN(ta, a->Step({ra.Uniform(-1, 1), ra.Uniform(-1, 1)}));
      ASSERT_OK_AND_ASSIGN(tb, b->Step({rb.Uniform(-1, 1), rb.Uniform(-1, 1)}));
      ASSERT_EQ(ta.observation, tb.observation);
      ASSERT_EQ(ta.reward, tb.reward);
      EXPECT_FALSE(ta.terminated);
      ++steps;
    }
    EXPECT_EQ(steps, 1000);
    EXPECT_TRUE(ta.truncated);
    EXPECT_EQ(ta.discount, 1.0);
    EXPECT_THAT(a->Step({0.0, 0.0}), StatusIs(absl::StatusCode::kFailedPrecondition, _));
    ASSERT_OK_AND_ASSIGN(tb, b->Reset(22));
    ASSERT_OK_AND_ASSIGN(ta, a->Reset(21));
    EXPECT_NE(ta.observation, tb.observation);
  }
}

TEST(ReacherTest, OutOfRangeContextsAreRejectedBeforeAnyStepAndThePreviousKept) {
  auto env = MakeEnv(ReacherVariant::kEasy);
  ASSERT_THAT(env->SetContext(Ctx(1.2, -1)), IsOk());
  for (double length : {0.0, 0.09, 2.01, -1.0, std::nan(""),
                        std::numeric_limits<double>::infinity()}) {
    EXPECT_THAT(env->SetContext(Ctx(length, 1)),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         AllOf(HasSubstr("length"), HasSubstr("reacher_easy"))))
        << length;
  }
  EXPECT_THAT(env->SetContext(Ctx(1.0, 0.5)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("action_factor=0.5")));
  EXPECT_THAT(env->SetContext(Context{{{"mass", 1.0}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("mass")));
  EXPECT_EQ(env->context().Get("length", 0), 1.2);
  EXPECT_EQ(env->context().Get("action_factor", 0), -1.0);
  // the domain's ends are accepted
  EXPECT_THAT(env->SetContext(Ctx(0.1, 1)), IsOk());
  EXPECT_THAT(env->SetContext(Ctx(2.0, 1)), IsOk());
}

// A length inside the domain whose scaled MJCF does not compile is an InvalidArgument from
// SetContext naming the length, with MuJoCo's message. With the shipped MJCF no length in the
// domain fails; a variant whose arm capsule starts at x = 0.06 degenerates at L = 0.5, where
// the scaled end 0.12 L meets the start.
TEST(ReacherTest, ALengthWhoseModelDoesNotCompileIsAnErrorNamingIt) {
  ASSERT_OK_AND_ASSIGN(std::string xml, ReadRunfile(ReacherEnv::kRunfile));
  const std::string arm = "fromto=\"0 0 0 0.12 0 0\"";
  ASSERT_NE(xml.find(arm), std::string::npos);
  xml.replace(xml.find(arm), arm.size(), "fromto=\"0.06 0 0 0.12 0 0\"");
  auto env = MakeEnv(ReacherVariant::kHard, xml);
  ASSERT_THAT(env->SetContext(Ctx(0.8, 1)), IsOk());
  EXPECT_THAT(env->SetContext(Ctx(0.5, 1)),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       AllOf(HasSubstr("length=0.5"), HasSubstr("reacher_hard"),
                             HasSubstr("does not compile"))));
  EXPECT_EQ(env->context().Get("length", 0), 0.8);  // the previous context stays
  EXPECT_THAT(env->Reset(0), IsOk());
  EXPECT_THAT(env->Step({0.0, 0.0}), IsOk());
}

TEST(ReacherTest, MjcfWithoutTheScaledElementsOrTheMocapTargetIsRejected) {
  ASSERT_OK_AND_ASSIGN(std::string xml, ReadRunfile(ReacherEnv::kRunfile));
  std::string no_mocap = xml;
  const std::string mocap = "mocap=\"true\"";
  ASSERT_NE(no_mocap.find(mocap), std::string::npos);
  no_mocap.replace(no_mocap.find(mocap), mocap.size(), "");
  EXPECT_THAT(ReacherEnv::Create(no_mocap, ReacherVariant::kEasy),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("mocap")));
  std::string no_finger_pos = xml;
  const std::string finger = "<body name=\"finger\" pos=\"0.12 0 0\">";
  ASSERT_NE(no_finger_pos.find(finger), std::string::npos);
  no_finger_pos.replace(no_finger_pos.find(finger), finger.size(), "<body name=\"finger\">");
  EXPECT_THAT(ReacherEnv::Create(no_finger_pos, ReacherVariant::kEasy),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("finger")));
}

TEST(ReacherTest, ContextTakesEffectAtTheNextReset) {
  auto env = MakeEnv(ReacherVariant::kEasy);
  ASSERT_THAT(env->Reset(0), IsOk());
  ASSERT_THAT(env->SetContext(Ctx(1.5, 1)), IsOk());
  const int finger = Id(env->model(), mjOBJ_BODY, "finger");
  EXPECT_NEAR(env->model().body_pos[3 * finger], 0.12, 1e-15);  // running episode: old arm
  ASSERT_THAT(env->Reset(0), IsOk());
  EXPECT_NEAR(env->model().body_pos[3 * finger], 0.18, 1e-15);
}

// Bang-bang play for whole episodes at both ends of the length domain, with both action
// factors: the simulation stays healthy (no MuJoCo bad-state warning, finite observations).
TEST(ReacherTest, EpisodesAtTheEndsOfTheLengthDomainStayHealthy) {
  auto env = MakeEnv(ReacherVariant::kEasy);
  Rng rng(9);
  for (double length : {ReacherEnv::kMinLength, ReacherEnv::kMaxLength}) {
    for (double factor : {-1.0, 1.0}) {
      ASSERT_THAT(env->SetContext(Ctx(length, factor)), IsOk());
      ASSERT_OK_AND_ASSIGN(TimeStep t, env->Reset(5));
      double max_speed = 0;
      while (!t.last()) {
        ASSERT_OK_AND_ASSIGN(t, env->Step({rng.Bernoulli(0.5) ? 1.0 : -1.0,
                                           rng.Bernoulli(0.5) ? 1.0 : -1.0}));
        for (double v : t.observation) ASSERT_TRUE(std::isfinite(v));
        max_speed = std::max({max_speed, std::abs(t.observation[4]), std::abs(t.observation[5])});
      }
      std::printf("length %.1f, action factor %+.0f: max joint speed %.1f rad/s\n", length,
                  factor, max_speed);
    }
  }
}

}  // namespace
}  // namespace ctxrl::envs::mujoco
