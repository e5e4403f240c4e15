#include "eval/statistics.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "base/rng.h"
#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::eval {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::AllOf;
using ::testing::DoubleEq;
using ::testing::DoubleNear;
using ::testing::HasSubstr;

ScoreMatrix Matrix(int rows, int cols, std::vector<double> row_major) {
  ScoreMatrix m(rows, cols);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) m(r, c) = row_major[static_cast<size_t>(r * cols + c)];
  }
  return m;
}

TEST(NormalizationTest, UsesPaperBounds) {
  ASSERT_OK_AND_ASSIGN(NormalizationBounds di, BoundsForEnv("di"));
  EXPECT_DOUBLE_EQ(Normalize(50.0, di), 0.5);
  ASSERT_OK_AND_ASSIGN(NormalizationBounds di_friction, BoundsForEnv("di_friction"));
  EXPECT_DOUBLE_EQ(Normalize(73.0, di_friction), 0.73);
  ASSERT_OK_AND_ASSIGN(NormalizationBounds ode, BoundsForEnv("ode"));
  EXPECT_DOUBLE_EQ(Normalize(179.0, ode), 0.895);
  for (const char* env :
       {"cartpole", "ball_in_cup", "walker", "reacher_easy", "reacher_hard", "cheetah_run"}) {
    ASSERT_OK_AND_ASSIGN(NormalizationBounds bounds, BoundsForEnv(env));
    EXPECT_DOUBLE_EQ(Normalize(740.0, bounds), 0.74) << env;
  }
  // walker2d: D4RL's expert return as the upper bound, not clipped either way
  ASSERT_OK_AND_ASSIGN(NormalizationBounds walker2d, BoundsForEnv("walker2d"));
  EXPECT_DOUBLE_EQ(Normalize(4592.3, walker2d), 1.0);
  EXPECT_LT(Normalize(-190.0, walker2d), 0.0);
  // hopper: D4RL's expert return too
  ASSERT_OK_AND_ASSIGN(NormalizationBounds hopper, BoundsForEnv("hopper"));
  EXPECT_DOUBLE_EQ(Normalize(3234.3, hopper), 1.0);
  EXPECT_DOUBLE_EQ(Normalize(1617.15, hopper), 0.5);
}

TEST(NormalizationTest, MinMaxWithNonZeroLowerBound) {
  EXPECT_DOUBLE_EQ(Normalize(15.0, NormalizationBounds{10.0, 30.0}), 0.25);
}

TEST(NormalizationTest, UnknownEnvNamesKnownOnes) {
  EXPECT_THAT(BoundsForEnv("cartpol"),
              StatusIs(absl::StatusCode::kNotFound,
                       AllOf(HasSubstr("'cartpol'"), HasSubstr("cartpole"),
                             HasSubstr("ball_in_cup"), HasSubstr("di_friction"))));
}

// Expected values below are worked by hand from scipy's rule: sort, drop
// floor(0.25 * n) from each end, average the rest.
TEST(MeanAndStdTest, IsNumpysMeanAndPopulationStd) {
  // numpy: mean 4.0, std (ddof = 0) sqrt(((2-4)^2 + (4-4)^2 + (6-4)^2) / 3) = sqrt(8 / 3)
  const auto [mean, stddev] = MeanAndStd({2.0, 4.0, 6.0});
  EXPECT_DOUBLE_EQ(mean, 4.0);
  EXPECT_DOUBLE_EQ(stddev, std::sqrt(8.0 / 3.0));
  EXPECT_EQ(MeanAndStd({7.5}), std::make_pair(7.5, 0.0));
}

TEST(TrimMeanTest, DropsQuarterFromEachEnd) {
  // n = 10: floor(2.5) = 2 cut per side, keeps 3..8
  EXPECT_DOUBLE_EQ(TrimMean({1, 2, 3, 4, 5, 6, 7, 8, 9, 1000}, 0.25), 5.5);
}

TEST(TrimMeanTest, FloorsCutWhenCountIsNotDivisibleByFour) {
  // n = 7: floor(1.75) = 1; sorted -50 1 3 5 7 10 100 -> (1+3+5+7+10)/5
  EXPECT_DOUBLE_EQ(TrimMean({10, 1, 7, 3, 100, 5, -50}, 0.25), 5.2);
  // n = 5: floor(1.25) = 1 -> (2+3+4)/3
  EXPECT_DOUBLE_EQ(TrimMean({50, 4, 1, 3, 2}, 0.25), 3.0);
  // n = 3: floor(0.75) = 0 -> plain mean
  EXPECT_DOUBLE_EQ(TrimMean({1, 2, 9}, 0.25), 4.0);
  // n = 6: floor(1.5) = 1 -> (1+2+3+10)/4
  EXPECT_DOUBLE_EQ(TrimMean({100, 0, 3, 2, 10, 1}, 0.25), 4.0);
}

TEST(TrimMeanTest, ZeroProportionIsMean) { EXPECT_DOUBLE_EQ(TrimMean({1, 2, 3, 10}, 0.0), 4.0); }

TEST(IqmTest, PoolsAllRunsAndTasks) {
  // 3 runs x 2 tasks = 6 values: 0 1 2 3 10 100 -> cut 1 each side -> (1+2+3+10)/4
  EXPECT_DOUBLE_EQ(Iqm(Matrix(3, 2, {0, 10, 1, 2, 3, 100})), 4.0);
  // the paper's 10 seeds x 6 envs: 1..60 keeps 16..45, mean 30.5
  ScoreMatrix m(10, 6);
  for (int i = 0; i < 60; ++i) m(i % 10, i / 10) = i + 1;
  EXPECT_DOUBLE_EQ(Iqm(m), 30.5);
}

TEST(AggregateTest, MedianAndMeanOfTaskMeans) {
  // task means 2, 5, 15
  ScoreMatrix three = Matrix(2, 3, {1, 4, 10, 3, 6, 20});
  EXPECT_DOUBLE_EQ(Median(three), 5.0);
  EXPECT_DOUBLE_EQ(Mean(three), 22.0 / 3.0);
  // task means 2, 5, 15, 7 -> median of an even count interpolates: (5 + 7) / 2
  ScoreMatrix four = Matrix(2, 4, {1, 4, 10, 6, 3, 6, 20, 8});
  EXPECT_DOUBLE_EQ(Median(four), 6.0);
}

TEST(AggregateTest, OptimalityGapClipsAtGamma) {
  // min(x, 1) = 0.5 1 0.2 1 -> mean 0.675 -> gap 0.325
  EXPECT_DOUBLE_EQ(OptimalityGap(Matrix(2, 2, {0.5, 1.5, 0.2, 1.0})), 0.325);
  EXPECT_DOUBLE_EQ(OptimalityGap(Matrix(1, 2, {0.5, 3.0}), /*gamma=*/2.0), 0.75);
}

TEST(PercentileTest, InterpolatesLikeNumpy) {
  EXPECT_DOUBLE_EQ(Percentile({4, 1, 3, 2}, 50.0), 2.5);
  EXPECT_DOUBLE_EQ(Percentile({5, 4, 3, 2, 1}, 2.5), 1.1);
  EXPECT_DOUBLE_EQ(Percentile({5, 4, 3, 2, 1}, 97.5), 4.9);
  EXPECT_DOUBLE_EQ(Percentile({5, 4, 3, 2, 1}, 100.0), 5.0);
  EXPECT_DOUBLE_EQ(Percentile({7}, 30.0), 7.0);
}

TEST(StratifiedBootstrapTest, SameSeedSameIntervalOtherSeedOther) {
  ScoreMatrix m(10, 6);
  Rng rng(3);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = rng.UniformDouble();
  BootstrapOptions options;
  options.reps = 1000;
  options.seed = 11;
  IntervalEstimate a = StratifiedBootstrapCi(m, Iqm, options);
  IntervalEstimate b = StratifiedBootstrapCi(m, Iqm, options);
  EXPECT_EQ(a.lower, b.lower);
  EXPECT_EQ(a.upper, b.upper);
  EXPECT_DOUBLE_EQ(a.point, Iqm(m));
  EXPECT_LT(a.lower, a.point);
  EXPECT_GT(a.upper, a.point);
  options.seed = 12;
  IntervalEstimate c = StratifiedBootstrapCi(m, Iqm, options);
  EXPECT_NE(a.lower, c.lower);
}

TEST(StratifiedBootstrapTest, ResamplesRunsOnlyWithinTasks) {
  // every run of a task has the same score: a within-task resample cannot change the
  // matrix, so the interval collapses (pooled resampling would not)
  ScoreMatrix m = Matrix(3, 2, {0.1, 0.9, 0.1, 0.9, 0.1, 0.9});
  BootstrapOptions options;
  options.reps = 200;
  for (const AggregateFn& f : {AggregateFn(Iqm), AggregateFn(Mean), AggregateFn(Median)}) {
    IntervalEstimate ci = StratifiedBootstrapCi(m, f, options);
    EXPECT_DOUBLE_EQ(ci.lower, 0.5);
    EXPECT_DOUBLE_EQ(ci.upper, 0.5);
  }
}

TEST(StratifiedBootstrapTest, IqmIntervalCoversTrueValueAboutNinetyFivePercent) {
  // Task means are symmetric about 0.5 and every task is N(mean, 0.1^2), so the pooled
  // population is symmetric about 0.5 and its interquartile mean is exactly 0.5.
  constexpr double kTaskMeans[] = {0.3, 0.4, 0.5, 0.5, 0.6, 0.7};
  constexpr int kExperiments = 200;
  Rng data_rng(2024);
  BootstrapOptions options;
  options.reps = 2000;
  int covered = 0;
  for (int experiment = 0; experiment < kExperiments; ++experiment) {
    ScoreMatrix m(10, 6);
    for (int task = 0; task < 6; ++task) {
      for (int run = 0; run < 10; ++run) m(run, task) = kTaskMeans[task] + 0.1 * data_rng.Normal();
    }
    options.seed = static_cast<uint64_t>(experiment);
    IntervalEstimate ci = StratifiedBootstrapCi(m, Iqm, options);
    if (ci.lower <= 0.5 && 0.5 <= ci.upper) ++covered;
  }
  const double coverage = static_cast<double>(covered) / kExperiments;
  RecordProperty("coverage", std::to_string(coverage));
  EXPECT_GE(coverage, 0.90);
  EXPECT_LE(coverage, 0.99);
}

TEST(ProbabilityOfImprovementTest, CountsPairsWithHalfTies) {
  // x = {3, 5}, y = {1, 2, 4}: 3 beats 1 and 2, 5 beats all -> 5 of 6 pairs
  EXPECT_DOUBLE_EQ(PairwiseProbabilityOfImprovement({3, 5}, {1, 2, 4}), 5.0 / 6.0);
  // x = {1, 2, 3}, y = {2}: 0 + 0.5 + 1 over 3 pairs
  EXPECT_DOUBLE_EQ(PairwiseProbabilityOfImprovement({1, 2, 3}, {2}), 0.5);
}

TEST(ProbabilityOfImprovementTest, IdenticalSamplesGiveOneHalf) {
  ScoreMatrix x = Matrix(4, 3, {0.1, 0.5, 0.9, 0.2, 0.5, 0.3, 0.7, 0.1, 0.3, 0.4, 0.6, 0.8});
  EXPECT_DOUBLE_EQ(ProbabilityOfImprovement(x, x), 0.5);
}

TEST(ProbabilityOfImprovementTest, DominatedSamplesGiveOneAndZero) {
  ScoreMatrix low = Matrix(3, 2, {0.1, 0.2, 0.3, 0.1, 0.2, 0.0});
  ScoreMatrix high = Matrix(2, 2, {0.5, 0.9, 0.8, 0.6});
  EXPECT_DOUBLE_EQ(ProbabilityOfImprovement(high, low), 1.0);
  EXPECT_DOUBLE_EQ(ProbabilityOfImprovement(low, high), 0.0);
}

TEST(ProbabilityOfImprovementTest, AveragesOverTasks) {
  // task 0: 5/6 as above; task 1: identical -> 1/2; mean 2/3
  ScoreMatrix x = Matrix(2, 2, {3, 7, 5, 7});
  ScoreMatrix y = Matrix(3, 2, {1, 7, 2, 7, 4, 7});
  EXPECT_THAT(ProbabilityOfImprovement(x, y), DoubleEq(2.0 / 3.0));
}

TEST(ProbabilityOfImprovementTest, IntervalBracketsPointAndRespectsDominance) {
  BootstrapOptions options;
  options.reps = 500;
  ScoreMatrix low = Matrix(3, 2, {0.1, 0.2, 0.3, 0.1, 0.2, 0.0});
  ScoreMatrix high = Matrix(2, 2, {0.5, 0.9, 0.8, 0.6});
  IntervalEstimate dominated = ProbabilityOfImprovementCi(high, low, options);
  EXPECT_DOUBLE_EQ(dominated.lower, 1.0);
  EXPECT_DOUBLE_EQ(dominated.upper, 1.0);

  ScoreMatrix x(10, 3);
  Rng rng(5);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = rng.UniformDouble();
  IntervalEstimate same = ProbabilityOfImprovementCi(x, x, options);
  EXPECT_DOUBLE_EQ(same.point, 0.5);
  EXPECT_LT(same.lower, 0.5);
  EXPECT_GT(same.upper, 0.5);
  EXPECT_THAT(same.upper - 0.5, DoubleNear(0.5 - same.lower, 0.1));
}

}  // namespace
}  // namespace ctxrl::eval
