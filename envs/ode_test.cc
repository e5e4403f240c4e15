#include "envs/ode.h"

#include <algorithm>
#include <cmath>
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

constexpr double kDt = 0.01;

// The reward buckets of docs/environments.md (Beukman's bounded reward).
double ExpectedReward(double x) {
  const double s = std::abs(x);
  if (s < 0.05) return 1.0;
  if (s < 0.1) return 0.5;
  if (s < 0.2) return 1.0 / 3.0;
  if (s < 0.5) return 0.25;
  if (s < 2.0) return 0.05;
  return 0.0;
}

TEST(OdeTest, SpecAndDefaults) {
  Ode ode;
  EXPECT_EQ(ode.spec().name, "ode");
  EXPECT_EQ(ode.spec().observation.dim, 1);
  EXPECT_EQ(ode.spec().action.dim, 2);
  EXPECT_EQ(ode.spec().max_episode_steps, 200);
  EXPECT_EQ(ode.context().ToString(), "c0=1,c1=0");
}

TEST(OdeTest, ResetIsUniformInMinusOneOne) {
  Ode ode;
  double lo = 1.0, hi = -1.0, sum = 0.0;
  for (uint64_t seed = 0; seed < 2000; ++seed) {
    ASSERT_OK_AND_ASSIGN(TimeStep ts, ode.Reset(seed));
    ASSERT_EQ(ts.observation.size(), 1u);
    lo = std::min(lo, ts.observation[0]);
    hi = std::max(hi, ts.observation[0]);
    sum += ts.observation[0];
  }
  EXPECT_GE(lo, -1.0);
  EXPECT_LT(hi, 1.0);
  EXPECT_LT(lo, -0.99);
  EXPECT_GT(hi, 0.99);
  EXPECT_NEAR(sum / 2000, 0.0, 0.05);  // 4 standard errors of U(-1, 1)'s mean
}

TEST(OdeTest, ConstantActionMatchesClosedForm) {
  // xdot = c0 a0 + c1 (a0^2 - a1^2) is constant, so x_n = x_0 + n dt xdot
  Ode ode;
  const double c0 = 2.0, c1 = -3.0, a0 = 0.5, a1 = 0.3;
  ASSERT_OK(ode.SetContext(Context{{{"c0", c0}, {"c1", c1}}}));
  ASSERT_OK_AND_ASSIGN(TimeStep ts, ode.Reset(9));
  const double x0 = ts.observation[0];
  const double xdot = c0 * a0 + c1 * (a0 * a0 - a1 * a1);  // 1 - 0.48 = 0.52
  for (int n = 1; n <= 50; ++n) {
    ASSERT_OK_AND_ASSIGN(ts, ode.Step(std::vector<double>{a0, a1}));
    EXPECT_NEAR(ts.observation[0], x0 + n * kDt * xdot, 1e-12) << "n=" << n;
  }
}

TEST(OdeTest, ActionIsAComplexNumber) {
  // a purely imaginary action a = i a1 gives a^2 = -a1^2: it moves x only through c1, and
  // downward for c1 > 0 (not upward, as a real a1^2 would)
  Ode ode;
  ASSERT_OK(ode.SetContext(Context{{{"c0", 4.0}, {"c1", 2.0}}}));
  ASSERT_OK_AND_ASSIGN(TimeStep ts, ode.Reset(1));
  const double x0 = ts.observation[0];
  ASSERT_OK_AND_ASSIGN(ts, ode.Step(std::vector<double>{0.0, 0.5}));
  EXPECT_NEAR(ts.observation[0], x0 - 2.0 * 0.25 * kDt, 1e-15);
  // and c0 multiplies only the real part
  ASSERT_OK(ode.SetContext(Context{{{"c0", 4.0}, {"c1", 0.0}}}));
  ASSERT_OK_AND_ASSIGN(ts, ode.Reset(1));
  ASSERT_OK_AND_ASSIGN(ts, ode.Step(std::vector<double>{0.0, 0.9}));
  EXPECT_EQ(ts.observation[0], x0);
}

TEST(OdeTest, StateIsClippedToTwenty) {
  Ode ode;
  ASSERT_OK(ode.SetContext(Context{{{"c0", 15.0}, {"c1", 0.0}}}));
  ASSERT_OK(ode.Reset(0).status());
  TimeStep ts;
  for (int n = 0; n < 200; ++n) {
    ASSERT_OK_AND_ASSIGN(ts, ode.Step(std::vector<double>{1.0, 0.0}));
    ASSERT_LE(ts.observation[0], 20.0);
  }
  EXPECT_EQ(ts.observation[0], 20.0);  // x0 + 200 * 0.15 > 20
  EXPECT_EQ(ts.reward, 0.0);
}

TEST(OdeTest, RewardFollowsTheBucketsOfTheNextState) {
  // steer x towards 0 and back out with a proportional controller and check each reward
  Ode ode;
  ASSERT_OK(ode.SetContext(Context{{{"c0", 5.0}, {"c1", 0.0}}}));
  ASSERT_OK_AND_ASSIGN(TimeStep ts, ode.Reset(3));
  std::vector<int> bucket_hits(6, 0);
  for (int t = 0; t < 200; ++t) {
    const double x = ts.observation[0];
    const double a0 = t < 100 ? -10.0 * x : 1.0;  // converge, then drive away (clipped to 1)
    ASSERT_OK_AND_ASSIGN(ts, ode.Step(std::vector<double>{a0, 0.0}));
    EXPECT_EQ(ts.reward, ExpectedReward(ts.observation[0])) << "x=" << ts.observation[0];
    EXPECT_EQ(ts.reward, Ode::Reward(ts.observation[0]));
    const double r = ts.reward;
    ++bucket_hits[r == 1.0 ? 0 : r == 0.5 ? 1 : r > 0.3 ? 2 : r == 0.25 ? 3 : r > 0 ? 4 : 5];
  }
  EXPECT_GT(bucket_hits[0], 0);
  EXPECT_GT(bucket_hits[4], 0);
  EXPECT_GT(bucket_hits[5], 0);
  // the buckets' edges are exclusive upper bounds
  EXPECT_EQ(Ode::Reward(0.05), 0.5);
  EXPECT_EQ(Ode::Reward(-0.1), 1.0 / 3.0);
  EXPECT_EQ(Ode::Reward(0.2), 0.25);
  EXPECT_EQ(Ode::Reward(0.5), 0.05);
  EXPECT_EQ(Ode::Reward(2.0), 0.0);
}

TEST(OdeTest, TruncatesAfterTwoHundredSteps) {
  Ode ode;
  EXPECT_THAT(ode.Step(std::vector<double>{0.0, 0.0}),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("before Reset")));
  ASSERT_OK(ode.Reset(0).status());
  for (int t = 1; t <= 200; ++t) {
    ASSERT_OK_AND_ASSIGN(TimeStep ts, ode.Step(std::vector<double>{0.1, 0.1}));
    EXPECT_FALSE(ts.terminated);
    EXPECT_EQ(ts.discount, 1.0);
    EXPECT_EQ(ts.truncated, t == 200);
    EXPECT_EQ(ts.last(), t == 200);
  }
  EXPECT_THAT(ode.Step(std::vector<double>{0.0, 0.0}),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("after the last step")));
}

TEST(OdeTest, OutOfBoundsActionsAreClipped) {
  Ode a, b;
  ASSERT_OK(a.SetContext(Context{{{"c0", 1.5}, {"c1", -2.0}}}));
  ASSERT_OK(b.SetContext(Context{{{"c0", 1.5}, {"c1", -2.0}}}));
  ASSERT_OK(a.Reset(5).status());
  ASSERT_OK(b.Reset(5).status());
  ASSERT_OK_AND_ASSIGN(TimeStep ta, a.Step(std::vector<double>{3.0, -9.0}));
  ASSERT_OK_AND_ASSIGN(TimeStep tb, b.Step(std::vector<double>{1.0, -1.0}));
  EXPECT_EQ(ta.observation, tb.observation);
}

TEST(OdeTest, RejectsNonFiniteContexts) {
  Ode ode;
  EXPECT_THAT(ode.SetContext(Context{{{"c1", INFINITY}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("c1")));
  EXPECT_THAT(ode.SetContext(Context{{{"c0", -1e6}}}), IsOk());
}

}  // namespace
}  // namespace ctxrl::envs
