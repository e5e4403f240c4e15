#include "envs/mujoco/ball_in_cup.h"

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

// published geometry: cup body at z 0.6, string end 0.108 below it, ball body at z 0.2
constexpr double kCupZ = 0.6;
constexpr double kStringEndZ = kCupZ - 0.108;
constexpr double kBallBodyZ = 0.2;

std::unique_ptr<BallInCupEnv> MakeEnv() {
  absl::StatusOr<std::string> xml = ReadRunfile(BallInCupEnv::kRunfile);
  CTXRL_CHECK(xml.ok()) << xml.status().ToString();
  absl::StatusOr<std::unique_ptr<BallInCupEnv>> env = BallInCupEnv::Create(*xml);
  CTXRL_CHECK(env.ok()) << env.status().ToString();
  return *std::move(env);
}

Context Ctx(double gravity, double distance) {
  return Context{{{"gravity", gravity}, {"distance", distance}}};
}

// The distance between the ball's centre and the string's end on the cup, from the site
// positions (not from MuJoCo's tendon length).
double StringSpan(const mjModel& m, const mjData& d) {
  const mjtNum* ball = d.site_xpos + 3 * Id(m, mjOBJ_SITE, "ball");
  const mjtNum* cup = d.site_xpos + 3 * Id(m, mjOBJ_SITE, "cup");
  return std::sqrt((ball[0] - cup[0]) * (ball[0] - cup[0]) +
                   (ball[1] - cup[1]) * (ball[1] - cup[1]) +
                   (ball[2] - cup[2]) * (ball[2] - cup[2]));
}

TEST(BallInCupTest, IsRegisteredWithTheSpecOfTheNotes) {
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Env> env, ::ctxrl::envs::MakeEnv("ball_in_cup"));
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.name, "ball_in_cup");
  EXPECT_EQ(spec.observation.dim, 8);
  EXPECT_EQ(spec.action.dim, 2);
  EXPECT_EQ(spec.max_episode_steps, 1000);
  ASSERT_EQ(spec.context_parameters.size(), 2u);
  EXPECT_EQ(spec.context_parameters[0].name, "gravity");
  EXPECT_EQ(spec.context_parameters[1].name, "distance");
}

TEST(BallInCupTest, PhysicsConstantsOfTheModel) {
  auto env = MakeEnv();
  const mjModel& m = env->context_model();
  EXPECT_DOUBLE_EQ(m.opt.timestep, 0.002);  // MuJoCo's default
  EXPECT_EQ(m.opt.integrator, mjINT_EULER);
  EXPECT_EQ(env->substeps(), 10);
  EXPECT_DOUBLE_EQ(m.actuator_gear[0], 5.0);
  EXPECT_DOUBLE_EQ(m.actuator_gear[6], 5.0);
  for (int j : {0, 1}) {  // cup_x, cup_z
    EXPECT_DOUBLE_EQ(m.dof_damping[j], 3.0);
    EXPECT_DOUBLE_EQ(m.jnt_stiffness[j], 20.0);
  }
  EXPECT_DOUBLE_EQ(m.tendon_range[0], 0.0);
  EXPECT_DOUBLE_EQ(m.tendon_range[1], 0.3);
  EXPECT_DOUBLE_EQ(m.geom_size[3 * Id(m, mjOBJ_GEOM, "ball")], 0.025);
  EXPECT_DOUBLE_EQ(m.body_pos[3 * Id(m, mjOBJ_BODY, "cup") + 2], kCupZ);
  EXPECT_DOUBLE_EQ(m.body_pos[3 * Id(m, mjOBJ_BODY, "ball") + 2], kBallBodyZ);
}

TEST(BallInCupTest, DistanceSetsTheStringAndRaisesTheBall) {
  auto env = MakeEnv();
  for (double d : {0.1, 0.24, 0.3, 0.36, 0.5}) {
    ASSERT_OK_AND_ASSIGN(MjModelPtr m, env->BuildModel(Ctx(9.81, d)));
    EXPECT_DOUBLE_EQ(m->tendon_range[0], 0.0);
    EXPECT_DOUBLE_EQ(m->tendon_range[1], d);
    const double ball_z = m->body_pos[3 * Id(*m, mjOBJ_BODY, "ball") + 2];
    EXPECT_NEAR(ball_z, kBallBodyZ + 0.3 - d, 1e-12);
    // at rest the ball hangs d - 0.008 below the string's end, as 0.292 for the default
    EXPECT_NEAR(kStringEndZ - ball_z, d - 0.008, 1e-12);
    EXPECT_DOUBLE_EQ(m->body_pos[3 * Id(*m, mjOBJ_BODY, "cup") + 2], kCupZ);
    EXPECT_DOUBLE_EQ(m->opt.gravity[2], -9.81);
  }
}

TEST(BallInCupTest, ObservationIsPositionsThenVelocities) {
  auto env = MakeEnv();
  ASSERT_THAT(env->Reset(1), IsOk());
  ASSERT_OK_AND_ASSIGN(TimeStep t, env->Step({0.5, -0.5}));
  ASSERT_EQ(t.observation.size(), 8u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(t.observation[i], env->data().qpos[i]);
    EXPECT_EQ(t.observation[4 + i], env->data().qvel[i]);
  }
}

TEST(BallInCupTest, InitialBallPositionIsRandomAndCollisionFree) {
  auto env = MakeEnv();
  double min_x = 1, max_x = -1, min_z = 1, max_z = -1;
  for (uint64_t seed = 0; seed < 300; ++seed) {
    ASSERT_OK_AND_ASSIGN(TimeStep t, env->Reset(seed));
    const mjData& d = env->data();
    EXPECT_EQ(d.ncon, 0);
    EXPECT_EQ(t.observation[0], 0.0);  // cup at its origin
    EXPECT_EQ(t.observation[1], 0.0);
    for (int i = 4; i < 8; ++i) EXPECT_EQ(t.observation[i], 0.0);
    min_x = std::min(min_x, d.qpos[2]);
    max_x = std::max(max_x, d.qpos[2]);
    min_z = std::min(min_z, d.qpos[3]);
    max_z = std::max(max_z, d.qpos[3]);
  }
  EXPECT_GE(min_x, -0.2);
  EXPECT_LE(max_x, 0.2);
  EXPECT_GE(min_z, 0.2);
  EXPECT_LE(max_z, 0.5);
  EXPECT_LT(min_x, -0.18);
  EXPECT_GT(max_x, 0.18);
  EXPECT_LT(min_z, 0.22);
  EXPECT_GT(max_z, 0.48);
}

// The string never lets the ball farther from the cup than its length, up to the softness of
// MuJoCo's limit constraint, for every string length, under random cup motion. The limit is
// soft (default solref: 0.02 s time constant), so a ball snapping the string taut at ~2 m/s
// overshoots by a few cm before it is pulled back; a missing or wrong limit would let it fall
// tens of cm farther (to the floor). For short strings the reference's start region lies beyond
// the string; the first steps pull the ball in.
TEST(BallInCupPhysicsTest, BallStaysWithinTheStringLength) {
  auto env = MakeEnv();
  Rng rng(17);
  for (double d : {0.1, 0.24, 0.3, 0.36, 0.5}) {
    ASSERT_THAT(env->SetContext(Ctx(9.81, d)), IsOk());
    double worst_after_settling = 0, worst_start = 0;
    for (uint64_t seed = 0; seed < 4; ++seed) {
      ASSERT_THAT(env->Reset(seed), IsOk());
      worst_start = std::max(worst_start, StringSpan(env->model(), env->data()) - d);
      for (int step = 1; step <= 400; ++step) {
        // bang-bang cup motion, switching at random: the hardest jerks on the string
        ASSERT_THAT(env->Step({rng.Bernoulli(0.5) ? 1.0 : -1.0, rng.Bernoulli(0.5) ? 1.0 : -1.0}),
                    IsOk());
        const double excess = StringSpan(env->model(), env->data()) - d;
        if (step > 25) worst_after_settling = std::max(worst_after_settling, excess);
      }
    }
    std::printf("distance %.2f: start excess %.4f m, worst excess after 0.5 s %.4f m\n", d,
                worst_start, worst_after_settling);
    EXPECT_LT(worst_after_settling, 0.04) << "distance " << d;
  }
}

TEST(BallInCupPhysicsTest, HangingBallRestsAtTheStringLength) {
  auto env = MakeEnv();
  for (double d : {0.1, 0.3, 0.5}) {
    ASSERT_THAT(env->SetContext(Ctx(9.81, d)), IsOk());
    ASSERT_THAT(env->Reset(5), IsOk());
    for (int step = 0; step < 500; ++step) ASSERT_THAT(env->Step({0.0, 0.0}), IsOk());  // 10 s
    const double span = StringSpan(env->model(), env->data());
    std::printf("distance %.2f: span at rest %.5f m\n", d, span);
    // the floor (z = 0) holds up a ball on a string longer than the cup's height allows
    const double ball_z = env->data().xpos[3 * Id(env->model(), mjOBJ_BODY, "ball") + 2];
    if (ball_z > 0.03) {
      EXPECT_NEAR(span, d, 0.005) << "distance " << d;
    }
    EXPECT_LE(span, d + 0.005);
  }
}

TEST(BallInCupPhysicsTest, GravityIsTheBallsFreeFallAcceleration) {
  auto env = MakeEnv();
  for (double g : {1.0, 9.81, 20.0}) {
    ASSERT_THAT(env->SetContext(Ctx(g, 0.3)), IsOk());
    ASSERT_THAT(env->Reset(0), IsOk());
    // hold the ball at rest 0.15 m below the string's end: slack string, touching nothing
    mjData& d = env->mutable_data();
    d.qpos[2] = 0.0;
    d.qpos[3] = (kStringEndZ - 0.15) - kBallBodyZ;
    for (int i = 0; i < 4; ++i) d.qvel[i] = 0.0;
    mj_forward(&env->model(), &d);
    ASSERT_EQ(d.ncon, 0);
    ASSERT_OK_AND_ASSIGN(TimeStep t, env->Step({0.0, 0.0}));
    // one control step of 0.02 s: v_z = -g t, v_x = 0
    EXPECT_NEAR(t.observation[7], -g * 0.02, 1e-9) << "g " << g;
    EXPECT_NEAR(t.observation[6], 0.0, 1e-12);
  }
}

TEST(BallInCupTest, RewardIsOneExactlyWhenTheBallIsInTheCup) {
  auto env = MakeEnv();
  ASSERT_THAT(env->Reset(0), IsOk());
  // place the ball at rest at the target's centre: 0.05 m above the cup's bottom
  mjData& d = env->mutable_data();
  d.qpos[2] = 0.0;
  d.qpos[3] = (kCupZ - 0.05) - kBallBodyZ;
  mj_forward(&env->model(), &d);
  ASSERT_OK_AND_ASSIGN(TimeStep t, env->Step({0.0, 0.0}));
  EXPECT_EQ(t.reward, 1.0);
  // 0.03 m to the side of the target centre is outside the 0.025 m tolerance
  d.qpos[2] = 0.03;
  d.qpos[3] = (kCupZ - 0.05) - kBallBodyZ;
  d.qvel[2] = d.qvel[3] = 0.0;
  mj_forward(&env->model(), &d);
  ASSERT_OK_AND_ASSIGN(t, env->Step({0.0, 0.0}));
  EXPECT_EQ(t.reward, 0.0);

  // over random play the reward is the indicator of |ball - target| < 0.025 in x and z
  Rng rng(2);
  const int ball = Id(env->model(), mjOBJ_BODY, "ball");
  const int target = Id(env->model(), mjOBJ_SITE, "target");
  for (uint64_t seed = 0; seed < 3; ++seed) {
    ASSERT_THAT(env->Reset(seed), IsOk());
    for (int i = 0; i < 300; ++i) {
      ASSERT_OK_AND_ASSIGN(t, env->Step({rng.Uniform(-1, 1), rng.Uniform(-1, 1)}));
      const mjData& s = env->data();
      const bool inside = std::abs(s.site_xpos[3 * target] - s.xpos[3 * ball]) < 0.025 &&
                          std::abs(s.site_xpos[3 * target + 2] - s.xpos[3 * ball + 2]) < 0.025;
      ASSERT_EQ(t.reward, inside ? 1.0 : 0.0);
    }
  }
}

TEST(BallInCupTest, InvalidContextsAreRejected) {
  auto env = MakeEnv();
  EXPECT_THAT(env->SetContext(Ctx(-9.81, 0.3)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("gravity")));
  EXPECT_THAT(env->SetContext(Ctx(9.81, 0.0)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("distance")));
  EXPECT_THAT(env->SetContext(Ctx(9.81, 1.0)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("distance")));
  EXPECT_THAT(env->SetContext(Context{{{"mass", 1.0}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("mass")));
  EXPECT_THAT(env->SetContext(Ctx(0.0, 0.05)), IsOk());
  EXPECT_THAT(env->SetContext(Ctx(20.0, 0.9)), IsOk());
  EXPECT_THAT(env->Reset(3), IsOk());
}

TEST(BallInCupTest, SameSeedSameTrajectoryAndTruncation) {
  auto a = MakeEnv();
  auto b = MakeEnv();
  ASSERT_THAT(a->SetContext(Ctx(11.0, 0.26)), IsOk());
  ASSERT_THAT(b->SetContext(Ctx(11.0, 0.26)), IsOk());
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
    ++steps;
  }
  EXPECT_EQ(steps, 1000);
  EXPECT_TRUE(ta.truncated);
  EXPECT_FALSE(ta.terminated);
  EXPECT_EQ(ta.discount, 1.0);
  EXPECT_THAT(a->Step({0.0, 0.0}), StatusIs(absl::StatusCode::kFailedPrecondition, _));
  ASSERT_OK_AND_ASSIGN(tb, b->Reset(22));
  ASSERT_OK_AND_ASSIGN(ta, a->Reset(21));
  EXPECT_NE(ta.observation, tb.observation);
}

}  // namespace
}  // namespace ctxrl::envs::mujoco
