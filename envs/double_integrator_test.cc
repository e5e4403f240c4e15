#include "envs/double_integrator.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "base/status_matchers.h"
#include "envs/env.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::envs {
namespace {

using ::ctxrl::testing::IsOk;
using ::ctxrl::testing::StatusIs;
using ::testing::HasSubstr;

constexpr double kDt = 0.1;

double Sign(double x) { return x > 0 ? 1.0 : -1.0; }

// A deterministic, sign-varying action sequence in [-1, 1]^2 (no RNG needed).
std::vector<double> WigglyAction(int t) { return {std::sin(0.7 * t + 0.3), std::cos(1.3 * t)}; }

TEST(DoubleIntegratorTest, SpecMatchesTheReference) {
  DoubleIntegrator di(DoubleIntegrator::Variant::kFrictionless);
  EXPECT_EQ(di.spec().name, "di");
  EXPECT_EQ(di.spec().observation.dim, 4);
  EXPECT_EQ(di.spec().action.dim, 2);
  EXPECT_EQ(di.spec().max_episode_steps, 100);
  ASSERT_EQ(di.spec().context_parameters.size(), 2u);
  EXPECT_EQ(di.spec().context_parameters[0].name, "mass");
  EXPECT_EQ(di.spec().context_parameters[1].name, "action_factor");
  DoubleIntegrator dif(DoubleIntegrator::Variant::kFriction);
  EXPECT_EQ(dif.spec().name, "di_friction");
  EXPECT_EQ(dif.spec().context_parameters[1].name, "friction");
  EXPECT_EQ(dif.context().ToString(), "mass=1,friction=1");
}

TEST(DoubleIntegratorTest, ResetStartsAtRestInACorner) {
  DoubleIntegrator di(DoubleIntegrator::Variant::kFrictionless);
  int quadrant_count[4] = {0, 0, 0, 0};
  for (uint64_t seed = 0; seed < 400; ++seed) {
    ASSERT_OK_AND_ASSIGN(TimeStep ts, di.Reset(seed));
    EXPECT_EQ(ts.type, StepType::kFirst);
    ASSERT_EQ(ts.observation.size(), 4u);
    EXPECT_GT(std::abs(ts.observation[0]), 0.8);
    EXPECT_GT(std::abs(ts.observation[1]), 0.8);
    EXPECT_LE(std::abs(ts.observation[0]), 1.0);
    EXPECT_LE(std::abs(ts.observation[1]), 1.0);
    EXPECT_EQ(ts.observation[2], 0.0);
    EXPECT_EQ(ts.observation[3], 0.0);
    ++quadrant_count[(ts.observation[0] > 0) + 2 * (ts.observation[1] > 0)];
  }
  // all four corners are used (each has probability 1/4)
  for (int count : quadrant_count) EXPECT_GT(count, 50);
}

TEST(DoubleIntegratorTest, FrictionlessConstantForceMatchesClosedForm) {
  // from rest, with force F toward the centre: v_n = n F dt / m and, since the position is
  // advanced with the old velocity, p_n = p_0 + F dt^2 / m * n (n - 1) / 2 (before any clip)
  DoubleIntegrator di(DoubleIntegrator::Variant::kFrictionless);
  const double m = 1.5;
  ASSERT_OK(di.SetContext(Context{{{"mass", m}}}));
  ASSERT_OK_AND_ASSIGN(TimeStep ts, di.Reset(3));
  const double p0[2] = {ts.observation[0], ts.observation[1]};
  const double force[2] = {-Sign(p0[0]), -0.5 * Sign(p0[1])};
  for (int n = 1; n <= 12; ++n) {
    ASSERT_OK_AND_ASSIGN(ts, di.Step(std::vector<double>{force[0], force[1]}));
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(ts.observation[2 + i], n * force[i] * kDt / m, 1e-12) << "n=" << n;
      EXPECT_NEAR(ts.observation[i], p0[i] + force[i] * kDt * kDt / m * n * (n - 1) / 2.0, 1e-12)
          << "n=" << n;
    }
  }
}

TEST(DoubleIntegratorTest, FrictionConstantForceMatchesClosedForm) {
  // v_{n+1} = a v_n + b with a = 1 - dt f / m, b = F dt / m:
  //   v_n = F / f (1 - a^n),   p_n = p_0 + dt F / f (n - (1 - a^n) / (1 - a))
  DoubleIntegrator di(DoubleIntegrator::Variant::kFriction);
  const double m = 0.8, f = 1.2;
  ASSERT_OK(di.SetContext(Context{{{"mass", m}, {"friction", f}}}));
  ASSERT_OK_AND_ASSIGN(TimeStep ts, di.Reset(11));
  const double p0[2] = {ts.observation[0], ts.observation[1]};
  const double force[2] = {-Sign(p0[0]), -0.3 * Sign(p0[1])};
  const double a = 1.0 - kDt * f / m;
  for (int n = 1; n <= 15; ++n) {
    ASSERT_OK_AND_ASSIGN(ts, di.Step(std::vector<double>{force[0], force[1]}));
    const double an = std::pow(a, n);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(ts.observation[2 + i], force[i] / f * (1.0 - an), 1e-12) << "n=" << n;
      EXPECT_NEAR(ts.observation[i], p0[i] + kDt * force[i] / f * (n - (1.0 - an) / (1.0 - a)),
                  1e-12)
          << "n=" << n;
    }
  }
}

TEST(DoubleIntegratorTest, FrictionlessVariantHasNoDrag) {
  // with zero force after a push, the frictionless velocity stays constant
  DoubleIntegrator di(DoubleIntegrator::Variant::kFrictionless);
  ASSERT_OK_AND_ASSIGN(TimeStep ts, di.Reset(5));
  const double s = -Sign(ts.observation[0]);
  ASSERT_OK_AND_ASSIGN(ts, di.Step(std::vector<double>{s, 0.0}));
  const double v = ts.observation[2];
  EXPECT_NEAR(v, s * kDt, 1e-15);
  for (int n = 0; n < 5; ++n) {
    ASSERT_OK_AND_ASSIGN(ts, di.Step(std::vector<double>{0.0, 0.0}));
    EXPECT_EQ(ts.observation[2], v);
  }
}

TEST(DoubleIntegratorTest, ActuatorFactorMinusOneMirrorsTheResponse) {
  DoubleIntegrator plus(DoubleIntegrator::Variant::kFrictionless);
  DoubleIntegrator minus(DoubleIntegrator::Variant::kFrictionless);
  DoubleIntegrator negated(DoubleIntegrator::Variant::kFrictionless);
  ASSERT_OK(plus.SetContext(Context{{{"mass", 0.7}, {"action_factor", 1.0}}}));
  ASSERT_OK(minus.SetContext(Context{{{"mass", 0.7}, {"action_factor", -1.0}}}));
  ASSERT_OK(negated.SetContext(Context{{{"mass", 0.7}, {"action_factor", 1.0}}}));
  // a start at least 0.1 from the walls, so that 20 small pushes reach no wall in either run
  uint64_t seed = 0;
  ASSERT_OK_AND_ASSIGN(TimeStep tp, plus.Reset(seed));
  while (std::abs(tp.observation[0]) > 0.9 || std::abs(tp.observation[1]) > 0.9) {
    ASSERT_OK_AND_ASSIGN(tp, plus.Reset(++seed));
  }
  ASSERT_OK_AND_ASSIGN(TimeStep tm, minus.Reset(seed));
  ASSERT_OK_AND_ASSIGN(TimeStep tn, negated.Reset(seed));
  const std::vector<double> p0 = tp.observation;
  bool differs = false;
  for (int t = 0; t < 20; ++t) {
    std::vector<double> a = WigglyAction(t);
    for (double& x : a) x *= 0.3;  // |dp| <= 0.3 dt^2 / 0.7 * 20 * 19 / 2 < 0.09
    ASSERT_OK_AND_ASSIGN(tp, plus.Step(a));
    ASSERT_OK_AND_ASSIGN(tm, minus.Step(a));
    ASSERT_OK_AND_ASSIGN(tn, negated.Step(std::vector<double>{-a[0], -a[1]}));
    // factor -1 under a is exactly factor +1 under -a
    EXPECT_EQ(tm.observation, tn.observation) << "t=" << t;
    // and the response is the mirror image about the start state
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(tm.observation[i] - p0[i], -(tp.observation[i] - p0[i]), 1e-12) << "t=" << t;
      EXPECT_NEAR(tm.observation[2 + i], -tp.observation[2 + i], 1e-12) << "t=" << t;
      ASSERT_LT(std::abs(tp.observation[i]), 1.0);
      ASSERT_LT(std::abs(tm.observation[i]), 1.0);
    }
    differs |= tm.observation != tp.observation;
  }
  EXPECT_TRUE(differs);
}

TEST(DoubleIntegratorTest, StateIsClippedToTheBox) {
  // a light mass pushed outward from its corner: v saturates at 1 and p stays at the wall
  DoubleIntegrator di(DoubleIntegrator::Variant::kFrictionless);
  ASSERT_OK(di.SetContext(Context{{{"mass", 0.05}}}));
  ASSERT_OK_AND_ASSIGN(TimeStep ts, di.Reset(8));
  const double s[2] = {Sign(ts.observation[0]), Sign(ts.observation[1])};
  for (int n = 0; n < 10; ++n) {
    ASSERT_OK_AND_ASSIGN(ts, di.Step(std::vector<double>{s[0], s[1]}));
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(ts.observation[2 + i], s[i]) << "velocity saturates at once (F dt / m = 2)";
      if (n >= 2) {
        EXPECT_EQ(ts.observation[i], s[i]) << "at the wall from the third step on";
      }
    }
  }
}

TEST(DoubleIntegratorTest, OutOfBoundsActionsAreClipped) {
  DoubleIntegrator clipped(DoubleIntegrator::Variant::kFrictionless);
  DoubleIntegrator bounded(DoubleIntegrator::Variant::kFrictionless);
  ASSERT_OK(clipped.Reset(4).status());
  ASSERT_OK(bounded.Reset(4).status());
  for (int t = 0; t < 20; ++t) {
    const std::vector<double> a = WigglyAction(t);
    ASSERT_OK_AND_ASSIGN(TimeStep tc, clipped.Step(std::vector<double>{7.0 * a[0], 7.0 * a[1]}));
    ASSERT_OK_AND_ASSIGN(TimeStep tb,
                         bounded.Step(std::vector<double>{std::clamp(7.0 * a[0], -1.0, 1.0),
                                                          std::clamp(7.0 * a[1], -1.0, 1.0)}));
    EXPECT_EQ(tc.observation, tb.observation);
  }
}

TEST(DoubleIntegratorTest, SparseRewardIsOneExactlyWithinTheGoalRadius) {
  // a PD controller steers to the origin; reward must equal [||p|| <= 0.1] at every step
  DoubleIntegrator di(DoubleIntegrator::Variant::kFrictionless);
  ASSERT_OK(di.SetContext(Context{{{"mass", 0.5}}}));
  ASSERT_OK_AND_ASSIGN(TimeStep ts, di.Reset(2));
  double total = 0.0;
  while (!ts.last()) {
    const std::vector<double>& o = ts.observation;
    ASSERT_OK_AND_ASSIGN(
        ts, di.Step(std::vector<double>{-2.0 * o[0] - 1.5 * o[2], -2.0 * o[1] - 1.5 * o[3]}));
    const double distance = std::hypot(ts.observation[0], ts.observation[1]);
    EXPECT_EQ(ts.reward, distance <= 0.1 ? 1.0 : 0.0) << "distance " << distance;
    total += ts.reward;
  }
  EXPECT_GT(total, 50.0);  // the controller settles at the goal well within 100 steps
  EXPECT_LE(total, 100.0);
}

TEST(DoubleIntegratorTest, TruncatesAfterOneHundredStepsAndThenRefusesToStep) {
  DoubleIntegrator di(DoubleIntegrator::Variant::kFriction);
  EXPECT_THAT(di.Step(std::vector<double>{0.0, 0.0}),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("before Reset")));
  ASSERT_OK(di.Reset(0).status());
  for (int t = 1; t <= 100; ++t) {
    ASSERT_OK_AND_ASSIGN(TimeStep ts, di.Step(std::vector<double>{0.0, 0.0}));
    EXPECT_EQ(ts.discount, 1.0);
    EXPECT_FALSE(ts.terminated);
    EXPECT_EQ(ts.truncated, t == 100);
    EXPECT_EQ(ts.type, t == 100 ? StepType::kLast : StepType::kMid);
  }
  EXPECT_THAT(di.Step(std::vector<double>{0.0, 0.0}),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("after the last step")));
  EXPECT_OK(di.Reset(1).status());
  EXPECT_OK(di.Step(std::vector<double>{0.0, 0.0}).status());
}

TEST(DoubleIntegratorTest, ContextTakesEffectAtTheNextReset) {
  DoubleIntegrator changed(DoubleIntegrator::Variant::kFrictionless);
  DoubleIntegrator unchanged(DoubleIntegrator::Variant::kFrictionless);
  ASSERT_OK(changed.Reset(6).status());
  ASSERT_OK(unchanged.Reset(6).status());
  ASSERT_OK(changed.SetContext(Context{{{"mass", 0.2}}}));
  EXPECT_EQ(changed.context().ToString(), "mass=0.2,action_factor=1");
  ASSERT_OK_AND_ASSIGN(TimeStep a, changed.Step(std::vector<double>{0.5, 0.5}));
  ASSERT_OK_AND_ASSIGN(TimeStep b, unchanged.Step(std::vector<double>{0.5, 0.5}));
  EXPECT_EQ(a.observation, b.observation);  // the running episode keeps mass 1
  ASSERT_OK(changed.Reset(6).status());
  ASSERT_OK_AND_ASSIGN(a, changed.Step(std::vector<double>{0.5, 0.5}));
  EXPECT_NEAR(a.observation[2], 0.5 / 0.2 * kDt, 1e-12);
}

TEST(DoubleIntegratorTest, EachVariantRejectsTheOthersContextKey) {
  DoubleIntegrator di(DoubleIntegrator::Variant::kFrictionless);
  DoubleIntegrator dif(DoubleIntegrator::Variant::kFriction);
  EXPECT_THAT(di.SetContext(Context{{{"friction", 1.0}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("friction")));
  EXPECT_THAT(dif.SetContext(Context{{{"action_factor", -1.0}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("action_factor")));
  EXPECT_THAT(dif.SetContext(Context{{{"friction", -0.1}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("friction=-0.1")));
  EXPECT_THAT(dif.SetContext(Context{{{"friction", 0.0}}}), IsOk());
}

}  // namespace
}  // namespace ctxrl::envs
