#include "eval/oracle/double_integrator_oracle.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <vector>

#include "base/status_matchers.h"
#include "envs/double_integrator.h"
#include "envs/env.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::eval::oracle {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::HasSubstr;

// The DI step as docs/environments.md writes it, for starts the env cannot draw (any state)
// and for exhaustive searches (no allocation per step).
struct State {
  std::array<double, 2> p = {0.0, 0.0};
  std::array<double, 2> v = {0.0, 0.0};
};

double Step(const DoubleIntegratorModel& model, State& s, double ax, double ay) {
  const double action[2] = {ax, ay};
  const double decay = 1.0 - 0.1 * model.friction / model.mass;
  for (int i = 0; i < 2; ++i) {
    const double force =
        std::clamp(std::clamp(action[i], -1.0, 1.0) * model.action_factor, -1.0, 1.0);
    s.p[i] += s.v[i] * 0.1;
    s.v[i] = s.v[i] * decay + force / model.mass * 0.1;
    s.p[i] = std::clamp(s.p[i], -1.0, 1.0);
    s.v[i] = std::clamp(s.v[i], -1.0, 1.0);
  }
  return std::hypot(s.p[0], s.p[1]) <= 0.1 ? 1.0 : 0.0;
}

std::vector<double> Observation(const State& s) { return {s.p[0], s.p[1], s.v[0], s.v[1]}; }

// The oracle's rewards over `steps` steps from `start`.
std::vector<double> Rewards(const DoubleIntegratorModel& model, const State& start, int steps,
                            DoubleIntegratorOracle& oracle) {
  State s = start;
  EXPECT_OK(oracle.Reset(Observation(s), steps));
  std::vector<double> rewards;
  for (int t = 0; t < steps; ++t) {
    const std::vector<double> a = oracle.Act(Observation(s));
    rewards.push_back(Step(model, s, a[0], a[1]));
  }
  return rewards;
}

// Checks that the rewards are 0 before the planned entry and 1 from it on.
void ExpectEntersAtPlanAndStays(const std::vector<double>& rewards, int entry) {
  ASSERT_GE(entry, 1);
  for (int t = 1; t <= static_cast<int>(rewards.size()); ++t) {
    EXPECT_EQ(rewards[static_cast<size_t>(t - 1)], t >= entry ? 1.0 : 0.0) << "step " << t;
  }
}

TEST(DoubleIntegratorOracleTest, HeavyInvertedPointMassReachesTheGoalFromEveryCornerAndStays) {
  const DoubleIntegratorModel model{/*mass=*/2.0, /*friction=*/0.0, /*action_factor=*/-1.0};
  for (const State& start : {State{{1.0, 1.0}, {0, 0}}, State{{-1.0, 1.0}, {0, 0}},
                             State{{0.81, -0.99}, {0, 0}}, State{{-0.9, -0.85}, {0, 0}}}) {
    DoubleIntegratorOracle oracle(model);
    const std::vector<double> rewards = Rewards(model, start, 100, oracle);
    SCOPED_TRACE(::testing::Message() << "start " << start.p[0] << ", " << start.p[1]);
    ExpectEntersAtPlanAndStays(rewards, oracle.planned_entry());
    // mass 2: at most 0.05 m/s of speed gained per step; 0.9 m to go each way takes > 20 steps
    EXPECT_GT(oracle.planned_entry(), 20);
    EXPECT_LT(oracle.planned_entry(), 30);
    EXPECT_EQ(oracle.replans(), 0);
  }
}

TEST(DoubleIntegratorOracleTest, IgnoringTheActionFactorWouldFail) {
  // the same plan played on the flipped actuator pushes away from the goal
  const DoubleIntegratorModel told{1.0, 0.0, 1.0}, truth{1.0, 0.0, -1.0};
  DoubleIntegratorOracle oracle(told);
  State s{{0.9, 0.9}, {0, 0}};
  ASSERT_OK(oracle.Reset(Observation(s), 100));
  double episode_return = 0.0;
  for (int t = 0; t < 100; ++t) {
    const std::vector<double> a = oracle.Act(Observation(s));
    episode_return += Step(truth, s, a[0], a[1]);
  }
  EXPECT_LT(episode_return, 50.0);
}

TEST(DoubleIntegratorOracleTest, MovingStartsAndNegativeVelocityDecayReachTheGoal) {
  // friction / mass = 20: v' = -v + force (the velocity flips sign every step)
  const DoubleIntegratorModel flipping{0.1, 2.0, 1.0};
  // strong friction, heavy mass; and a start moving away from the goal at full speed
  const DoubleIntegratorModel sticky{1.9592, 0.3762, 1.0};
  const DoubleIntegratorModel light{0.5, 0.0, -1.0};
  for (const auto& [model, start] : {std::make_pair(flipping, State{{0.95, -0.9}, {0, 0}}),
                                     std::make_pair(sticky, State{{-0.85, 0.97}, {0, 0}}),
                                     std::make_pair(light, State{{0.5, 0.6}, {1.0, 0.5}}),
                                     std::make_pair(light, State{{0.05, 0.0}, {-1.0, -1.0}})}) {
    DoubleIntegratorOracle oracle(model);
    const std::vector<double> rewards = Rewards(model, start, 100, oracle);
    SCOPED_TRACE(::testing::Message() << "mass " << model.mass << " friction " << model.friction
                                      << " start " << start.p[0] << ", " << start.p[1]);
    ExpectEntersAtPlanAndStays(rewards, oracle.planned_entry());
    EXPECT_LE(oracle.planned_entry(), 30);
  }
}

TEST(DoubleIntegratorOracleTest, EpisodesInTheEnvEarnTheirPlannedReturnAndStayBelowTheBound) {
  for (const auto& [variant, context] :
       {std::make_pair(envs::DoubleIntegrator::Variant::kFrictionless,
                       envs::Context{{{"mass", 2.0}, {"action_factor", -1.0}}}),
        std::make_pair(envs::DoubleIntegrator::Variant::kFrictionless,
                       envs::Context{{{"mass", 0.5408}, {"action_factor", 1.0}}}),
        std::make_pair(envs::DoubleIntegrator::Variant::kFriction,
                       envs::Context{{{"mass", 1.5712}, {"friction", 1.9388}}})}) {
    envs::DoubleIntegrator env(variant);
    ASSERT_OK(env.SetContext(context));
    ASSERT_OK_AND_ASSIGN(const DoubleIntegratorModel model,
                         DoubleIntegratorModelFor(env.spec().name, context));
    for (uint64_t seed = 0; seed < 5; ++seed) {
      ASSERT_OK_AND_ASSIGN(envs::TimeStep ts, env.Reset(seed));
      const int bound = DoubleIntegratorReturnUpperBound(model, ts.observation, 100);
      DoubleIntegratorOracle oracle(model);
      ASSERT_OK(oracle.Reset(ts.observation, 100));
      double episode_return = 0.0;
      while (!ts.last()) {
        ASSERT_OK_AND_ASSIGN(ts, env.Step(oracle.Act(ts.observation)));
        episode_return += ts.reward;
      }
      SCOPED_TRACE(::testing::Message() << context.ToString() << " seed " << seed);
      EXPECT_EQ(episode_return, 101 - oracle.planned_entry());
      EXPECT_LE(episode_return, bound);
      EXPECT_GE(episode_return, bound - 3);
    }
  }
}

// The best return over all sequences of actions in {-1, 0, 1}^2 (bang-bang and coast, which
// include passing through the goal, leaving it and coming back), by depth-first search.
double ExhaustiveBest(const DoubleIntegratorModel& model, const State& s, int steps_left) {
  if (steps_left == 0) return 0.0;
  double best = 0.0;
  for (int ax = -1; ax <= 1; ++ax) {
    for (int ay = -1; ay <= 1; ++ay) {
      State next = s;
      const double reward = Step(model, next, ax, ay);
      best = std::max(best, reward + ExhaustiveBest(model, next, steps_left - 1));
    }
  }
  return best;
}

TEST(DoubleIntegratorOracleTest, IsAtLeastAsGoodAsEveryBangBangSequenceOverShortHorizons) {
  const DoubleIntegratorModel light{0.5, 0.0, 1.0}, heavy{1.5, 0.0, -1.0};
  const DoubleIntegratorModel friction{0.8, 1.2, 1.0};
  for (const auto& [model, start] : {std::make_pair(light, State{{0.3, -0.25}, {0, 0}}),
                                     std::make_pair(light, State{{0.33, 0.05}, {0, 0}}),
                                     std::make_pair(light, State{{0.23, -0.31}, {0.1, 0.2}}),
                                     std::make_pair(heavy, State{{-0.22, 0.15}, {0.4, 0}}),
                                     std::make_pair(heavy, State{{0.05, 0.21}, {0.2, -0.4}}),
                                     std::make_pair(friction, State{{0.28, 0.25}, {0, 0}}),
                                     std::make_pair(friction, State{{-0.31, 0.17}, {0.3, 0}})}) {
    const int steps = 7;  // 9^7 sequences
    const double exhaustive = ExhaustiveBest(model, start, steps);
    DoubleIntegratorOracle oracle(model);
    const std::vector<double> rewards = Rewards(model, start, steps, oracle);
    double oracle_return = 0.0;
    for (double r : rewards) oracle_return += r;
    SCOPED_TRACE(::testing::Message()
                 << "mass " << model.mass << " start " << start.p[0] << ", " << start.p[1]);
    EXPECT_GE(oracle_return, exhaustive);
    EXPECT_GT(oracle_return, 0.0);
  }
}

TEST(DoubleIntegratorOracleTest, SquareBoxIsNeverEarlierThanTheSearchedBox) {
  const DoubleIntegratorModel model{1.0, 0.0, 1.0};
  int earlier = 0;
  for (const State& start : {State{{0.95, 0.82}, {0, 0}}, State{{-0.99, 0.81}, {0, 0}},
                             State{{0.9, 0.9}, {0, 0}}, State{{-0.83, -0.97}, {0, 0}}}) {
    DoubleIntegratorOracle searched(model);
    DoubleIntegratorOracleOptions options;
    options.square_box = true;
    DoubleIntegratorOracle square(model, options);
    ASSERT_OK(searched.Reset(Observation(start), 100));
    ASSERT_OK(square.Reset(Observation(start), 100));
    EXPECT_LE(searched.planned_entry(), square.planned_entry());
    earlier += searched.planned_entry() < square.planned_entry();
  }
  EXPECT_GE(earlier, 1);  // asymmetric corners profit from a rectangle
}

TEST(DoubleIntegratorOracleTest, UpperBoundCountsTheStepsTheGoalIsReachable) {
  // at rest at the origin: reachable at every step; out of reach for a short horizon
  const DoubleIntegratorModel model{1.0, 0.0, 1.0};
  EXPECT_EQ(DoubleIntegratorReturnUpperBound(model, {0.0, 0.0, 0.0, 0.0}, 100), 100);
  EXPECT_EQ(DoubleIntegratorReturnUpperBound(model, {0.9, 0.9, 0.0, 0.0}, 5), 0);
  // 0.9 m to go on each axis needs at least 9 steps of at most 0.1 m (|v| <= 1)
  EXPECT_LE(DoubleIntegratorReturnUpperBound(model, {0.9, 0.9, 0.0, 0.0}, 100), 100 - 9);
}

TEST(DoubleIntegratorOracleTest, ShortHorizonWithoutAPlanFallsBackTowardsTheOrigin) {
  const DoubleIntegratorModel model{1.0, 0.0, -1.0};
  DoubleIntegratorOracle oracle(model);
  State s{{0.9, -0.9}, {0, 0}};
  ASSERT_OK(oracle.Reset(Observation(s), 3));
  EXPECT_EQ(oracle.planned_entry(), -1);
  const std::vector<double> a = oracle.Act(Observation(s));
  Step(model, s, a[0], a[1]);
  Step(model, s, a[0], a[1]);
  EXPECT_LT(s.p[0], 0.9);  // pushed towards the origin through the flipped actuator
  EXPECT_GT(s.p[1], -0.9);
}

TEST(DoubleIntegratorOracleTest, ModelReadsTheContextAndRejectsWhatItCannotModel) {
  ASSERT_OK_AND_ASSIGN(const DoubleIntegratorModel di,
                       DoubleIntegratorModelFor("di", {{{"mass", 0.5}, {"action_factor", -1.0}}}));
  EXPECT_EQ(di.mass, 0.5);
  EXPECT_EQ(di.friction, 0.0);
  EXPECT_EQ(di.action_factor, -1.0);
  EXPECT_DOUBLE_EQ(di.gain(), 0.2);
  ASSERT_OK_AND_ASSIGN(const DoubleIntegratorModel friction,
                       DoubleIntegratorModelFor("di_friction", {{{"mass", 2.0}}}));
  EXPECT_EQ(friction.friction, 1.0);  // the default
  EXPECT_DOUBLE_EQ(friction.decay(), 0.95);
  EXPECT_THAT(DoubleIntegratorModelFor("ode", {}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("'ode'")));
  EXPECT_THAT(DoubleIntegratorModelFor("di", {{{"mass", -1.0}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("mass")));
  EXPECT_THAT(DoubleIntegratorModelFor("di_friction", {{{"mass", 0.1}, {"friction", 2.5}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("> 20")));
}

TEST(DoubleIntegratorOracleTest, ResetRejectsAWrongObservationOrHorizon) {
  DoubleIntegratorOracle oracle(DoubleIntegratorModel{});
  EXPECT_THAT(oracle.Reset({0.0, 0.0}, 100),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("size 2")));
  EXPECT_THAT(oracle.Reset({0.0, 0.0, 0.0, 0.0}, 0),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("episode_steps 0")));
}

}  // namespace
}  // namespace ctxrl::eval::oracle
