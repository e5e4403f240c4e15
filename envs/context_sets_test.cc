#include "envs/context_sets.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "base/status_matchers.h"
#include "envs/env.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::envs {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

using Pairs = std::vector<std::pair<double, double>>;

Pairs AsPairs(const std::vector<Context>& contexts) {
  Pairs pairs;
  for (const Context& c : contexts) {
    EXPECT_EQ(c.values.size(), 2u);
    pairs.emplace_back(c.values[0].second, c.values[1].second);
  }
  return pairs;
}

Pairs SetOf(const std::string& env, ContextSetKind kind) {
  absl::StatusOr<std::vector<Context>> set = MakeContextSet(env, kind);
  EXPECT_TRUE(set.ok()) << set.status();
  return set.ok() ? AsPairs(*set) : Pairs{};
}

// Exact equality: the listed values are 4-decimal numbers and ours are rint(x*1e4)/1e4, so
// both sides are the double nearest to the same decimal.
void ExpectPairsEq(const Pairs& actual, const Pairs& expected) {
  ASSERT_EQ(actual.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(actual[i].first, expected[i].first) << "instance " << i;
    EXPECT_EQ(actual[i].second, expected[i].second) << "instance " << i;
  }
}

// The instances listed in docs/protocol.md.
TEST(ContextSetsTest, DiTrainMatchesTheListedInstances) {
  ExpectPairsEq(SetOf("di", ContextSetKind::kTrain),
                {{0.5, -1},    {0.5408, 1}, {0.602, -1},  {0.6429, 1}, {0.7041, -1},
                 {0.7653, -1}, {0.8061, 1}, {0.8673, -1}, {0.9082, 1}, {0.9694, -1},
                 {1.0306, -1}, {1.0714, 1}, {1.1327, -1}, {1.1735, 1}, {1.2347, -1},
                 {1.2959, -1}, {1.3367, 1}, {1.398, -1},  {1.4388, 1}, {1.5, 1}});
}

TEST(ContextSetsTest, DiEvalOutMassesMatchTheListedOnesUpToNumpyRounding) {
  const Pairs set = SetOf("di", ContextSetKind::kEvalOut);
  std::vector<double> masses;
  for (const auto& [mass, factor] : set) masses.push_back(mass);
  // The notes list 0.2137, 1.5713 and 1.9387 at positions 3, 11 and 18. Those three linspace
  // points are ties at the 5th decimal (0.21375, 1.57125, 1.93875 up to an ulp) whose binary
  // product x * 1e4 rounds to exactly k + 0.5, so numpy's rint(x * 1e4) / 1e4 goes to the even
  // k: 0.2138, 1.5712, 1.9388. The notes used correctly rounded decimal rounding (Python's
  // round(x, 4)), which looks at the binary x itself. The reference calls np.round, so ours
  // follow numpy; every other listed value (including all six train sets) agrees exactly.
  EXPECT_THAT(masses, ElementsAre(0.1, 0.1325, 0.1813, /*notes 0.2137*/ 0.2138, 0.2625, 0.3113,
                                  0.3438, 0.3925, 0.425, 0.4738, 1.5304, /*notes 1.5713*/ 1.5712,
                                  1.6325, 1.6733, 1.7346, 1.7958, 1.8367, 1.8979,
                                  /*notes 1.9387*/ 1.9388, 2.0));
  // "same af pattern" as the training set
  const Pairs train = SetOf("di", ContextSetKind::kTrain);
  for (size_t i = 0; i < set.size(); ++i) EXPECT_EQ(set[i].second, train[i].second) << i;
}

TEST(ContextSetsTest, TiesAtTheFifthDecimalFollowNumpyNotDecimalRounding) {
  // the 8th point of linspace(0.1, 0.49, 25) is the double nearest 0.21375, which is
  // 0.21374999999999999556: decimal rounding gives 0.2137, but x * 1e4 == 2137.5 exactly (the
  // product rounds up) and rint goes to even
  const double x = numpy::Linspace(0.1, 0.49, 25)[7];
  EXPECT_EQ(x, 0.21375);
  EXPECT_EQ(x * 10000.0, 2137.5);
  EXPECT_EQ(numpy::Round4(x), 0.2138);
}

TEST(ContextSetsTest, DiEvalInMassesStartAsListed) {
  const Pairs set = SetOf("di", ContextSetKind::kEvalIn);
  ASSERT_EQ(set.size(), 20u);
  EXPECT_EQ(set[0].first, 0.51);
  EXPECT_EQ(set[1].first, 0.55);
  EXPECT_EQ(set[2].first, 0.61);
  EXPECT_EQ(set[19].first, 1.49);
  const Pairs train = SetOf("di", ContextSetKind::kTrain);
  for (size_t i = 0; i < set.size(); ++i) EXPECT_EQ(set[i].second, train[i].second) << i;
}

TEST(ContextSetsTest, DiFrictionTrainMatchesTheListedInstances) {
  ExpectPairsEq(
      SetOf("di_friction", ContextSetKind::kTrain),
      {{0.5, 0.5},       {0.5408, 1.1327}, {0.602, 0.7653},  {0.6429, 1.398},  {0.7041, 1.0306},
       {0.7653, 0.6429}, {0.8061, 1.2959}, {0.8673, 0.9082}, {0.9286, 0.5408}, {0.9694, 1.1735},
       {1.0306, 0.8061}, {1.0714, 1.4388}, {1.1327, 1.0714}, {1.1939, 0.6837}, {1.2347, 1.3367},
       {1.2959, 0.949},  {1.3571, 0.5816}, {1.398, 1.2143},  {1.4592, 0.8469}, {1.5, 1.5}});
}

TEST(ContextSetsTest, OdeTrainMatchesTheListedInstances) {
  ExpectPairsEq(SetOf("ode", ContextSetKind::kTrain),
                {{-5, -5},           {-4.5918, 1.3265},  {-3.9796, -2.3469}, {-3.5714, 3.9796},
                 {-2.9592, 0.3061},  {-2.3469, -3.5714}, {-1.9388, 2.9592},  {-1.3265, -0.9184},
                 {-0.7143, -4.5918}, {-0.3061, 1.7347},  {0.3061, -1.9388},  {0.7143, 4.3878},
                 {1.3265, 0.7143},   {1.9388, -3.1633},  {2.3469, 3.3673},   {2.9592, -0.5102},
                 {3.5714, -4.1837},  {3.9796, 2.1429},   {4.5918, -1.5306},  {5, 5}});
}

TEST(ContextSetsTest, CartpoleTrainMatchesTheListedInstances) {
  ExpectPairsEq(SetOf("cartpole", ContextSetKind::kTrain),
                {{0.3, -1},    {0.3224, 1}, {0.3561, -1}, {0.3786, 1}, {0.4122, -1},
                 {0.4459, -1}, {0.4684, 1}, {0.502, -1},  {0.5245, 1}, {0.5582, -1},
                 {0.5918, -1}, {0.6143, 1}, {0.648, -1},  {0.6704, 1}, {0.7041, -1},
                 {0.7378, -1}, {0.7602, 1}, {0.7939, -1}, {0.8163, 1}, {0.85, 1}});
}

TEST(ContextSetsTest, BallInCupTrainMatchesTheListedInstances) {
  ExpectPairsEq(SetOf("ball_in_cup", ContextSetKind::kTrain),
                {{8, 0.24},         {8.1633, 0.3159},  {8.4082, 0.2718},  {8.5714, 0.3478},
                 {8.8163, 0.3037},  {9.0612, 0.2571},  {9.2245, 0.3355},  {9.4694, 0.289},
                 {9.7143, 0.2449},  {9.8776, 0.3208},  {10.1224, 0.2767}, {10.2857, 0.3527},
                 {10.5306, 0.3086}, {10.7755, 0.262},  {10.9388, 0.3404}, {11.1837, 0.2939},
                 {11.4286, 0.2498}, {11.5918, 0.3257}, {11.8367, 0.2816}, {12, 0.36}});
}

TEST(ContextSetsTest, WalkerTrainMatchesTheListedInstances) {
  ExpectPairsEq(
      SetOf("walker", ContextSetKind::kTrain),
      {{4.91, 0.5},     {5.31, 1.1327},  {5.91, 0.7653},  {6.31, 1.398},   {6.91, 1.0306},
       {7.51, 0.6429},  {7.91, 1.2959},  {8.51, 0.9082},  {9.11, 0.5408},  {9.51, 1.1735},
       {10.11, 0.8061}, {10.51, 1.4388}, {11.11, 1.0714}, {11.71, 0.6837}, {12.11, 1.3367},
       {12.71, 0.949},  {13.31, 0.5816}, {13.71, 1.2143}, {14.31, 0.8469}, {14.71, 1.5}});
}

// The length x action_factor sets of the reachers and the cheetah (the later release's ranges,
// the same for all three: train [0.8, 1.2], eval_out [0.4, 1.6]), every instance of all three
// sets as docs/environments.md lists them: the picks land on mesh indices 0, 5, 10, 15, 20, 26,
// ..., 93, 99, so an even index (factor -1) eleven times and an odd one (+1) nine times, in the
// same pattern in every set.
TEST(ContextSetsTest, MorphologySetsMatchTheListedInstances) {
  const std::vector<double> factors = {-1, 1, -1, 1, -1, -1, 1, -1, 1, -1,
                                       -1, 1, -1, 1, -1, -1, 1, -1, 1, 1};
  auto with_factors = [&](const std::vector<double>& lengths) {
    Pairs pairs;
    for (size_t i = 0; i < lengths.size(); ++i) pairs.emplace_back(lengths[i], factors[i]);
    return pairs;
  };
  const Pairs train = with_factors({0.8, 0.8163, 0.8408, 0.8571, 0.8816, 0.9061, 0.9224,
                                    0.9469, 0.9633, 0.9878, 1.0122, 1.0286, 1.0531, 1.0694,
                                    1.0939, 1.1184, 1.1347, 1.1592, 1.1755, 1.2});
  // linspace(0.804, 1.196, 50): step 0.008
  const Pairs eval_in = with_factors({0.804, 0.82, 0.844, 0.86, 0.884, 0.908, 0.924, 0.948,
                                      0.964, 0.988, 1.012, 1.028, 1.052, 1.068, 1.092, 1.116,
                                      1.132, 1.156, 1.172, 1.196});
  const Pairs eval_out = with_factors({0.4, 0.433, 0.4825, 0.5155, 0.565, 0.6145, 0.6475,
                                       0.697, 0.73, 0.7795, 1.2205, 1.2535, 1.303, 1.336,
                                       1.3855, 1.435, 1.468, 1.5175, 1.5505, 1.6});
  for (const char* env : {"reacher_easy", "reacher_hard", "cheetah_run"}) {
    SCOPED_TRACE(env);
    ExpectPairsEq(SetOf(env, ContextSetKind::kTrain), train);
    ExpectPairsEq(SetOf(env, ContextSetKind::kEvalIn), eval_in);
    ExpectPairsEq(SetOf(env, ContextSetKind::kEvalOut), eval_out);
    ASSERT_OK_AND_ASSIGN(std::vector<Context> set, MakeContextSet(env, ContextSetKind::kTrain));
    EXPECT_EQ(set[1].ToString(), "length=0.8163,action_factor=1");
  }
}

// The later release's Walker2d uses walker's ranges, so walker's sets; eval_out as
// docs/environments.md lists it.
TEST(ContextSetsTest, Walker2dSetsAreWalkersAndMatchTheListedInstances) {
  for (ContextSetKind kind : kAllContextSetKinds) {
    EXPECT_EQ(SetOf("walker2d", kind), SetOf("walker", kind)) << ContextSetKindName(kind);
  }
  ExpectPairsEq(SetOf("walker2d", ContextSetKind::kEvalOut),
                {{0.98, 0.1},      {1.2993, 1.6325},  {1.7783, 0.3113},  {2.0977, 1.8979},
                 {2.5767, 1.5304}, {3.0557, 0.2138},  {3.375, 1.7958},   {3.854, 0.425},
                 {4.333, 0.1325},  {4.6523, 1.6733},  {15.0085, 0.3438}, {15.4095, 1.9388},
                 {16.011, 1.5712}, {16.6125, 0.2462}, {17.0135, 1.8367}, {17.615, 0.4575},
                 {18.2165, 0.165}, {18.6175, 1.7142}, {19.219, 0.3762},  {19.62, 2.0}});
}

// The later release's Hopper uses walker's ranges too, so walker's sets; every instance of the
// three sets as docs/environments.md lists them.
TEST(ContextSetsTest, HopperSetsAreWalkersAndMatchTheListedInstances) {
  for (ContextSetKind kind : kAllContextSetKinds) {
    EXPECT_EQ(SetOf("hopper", kind), SetOf("walker", kind)) << ContextSetKindName(kind);
  }
  ExpectPairsEq(
      SetOf("hopper", ContextSetKind::kTrain),
      {{4.91, 0.5},     {5.31, 1.1327},  {5.91, 0.7653},  {6.31, 1.398},   {6.91, 1.0306},
       {7.51, 0.6429},  {7.91, 1.2959},  {8.51, 0.9082},  {9.11, 0.5408},  {9.51, 1.1735},
       {10.11, 0.8061}, {10.51, 1.4388}, {11.11, 1.0714}, {11.71, 0.6837}, {12.11, 1.3367},
       {12.71, 0.949},  {13.31, 0.5816}, {13.71, 1.2143}, {14.31, 0.8469}, {14.71, 1.5}});
  ExpectPairsEq(
      SetOf("hopper", ContextSetKind::kEvalIn),
      {{5.008, 0.51},   {5.4, 1.13},     {5.988, 0.77},   {6.38, 1.39},    {6.968, 1.03},
       {7.556, 0.65},   {7.948, 1.29},   {8.536, 0.91},   {9.124, 0.55},   {9.516, 1.17},
       {10.104, 0.81},  {10.496, 1.43},  {11.084, 1.07},  {11.672, 0.69},  {12.064, 1.33},
       {12.652, 0.95},  {13.24, 0.59},   {13.632, 1.21},  {14.22, 0.85},   {14.612, 1.49}});
  ExpectPairsEq(SetOf("hopper", ContextSetKind::kEvalOut),
                {{0.98, 0.1},      {1.2993, 1.6325},  {1.7783, 0.3113},  {2.0977, 1.8979},
                 {2.5767, 1.5304}, {3.0557, 0.2138},  {3.375, 1.7958},   {3.854, 0.425},
                 {4.333, 0.1325},  {4.6523, 1.6733},  {15.0085, 0.3438}, {15.4095, 1.9388},
                 {16.011, 1.5712}, {16.6125, 0.2462}, {17.0135, 1.8367}, {17.615, 0.4575},
                 {18.2165, 0.165}, {18.6175, 1.7142}, {19.219, 0.3762},  {19.62, 2.0}});
  ASSERT_OK_AND_ASSIGN(std::vector<Context> set, MakeContextSet("hopper", ContextSetKind::kTrain));
  EXPECT_EQ(set[1].ToString(), "gravity=5.31,actuator_strength=1.1327");
}

TEST(ContextSetsTest, ContextVectorFollowsTheRangesOrderAndFillsDefaults) {
  ASSERT_OK_AND_ASSIGN(std::vector<ContextRange> ranges, ContextRanges("di"));
  Context context;
  context.values = {{"action_factor", -1.0}, {"mass", 0.7}};
  EXPECT_EQ(ContextVector(ranges, context), (std::vector<double>{0.7, -1.0}));
  Context mass_only;
  mass_only.values = {{"mass", 2.0}};
  EXPECT_EQ(ContextVector(ranges, mass_only), (std::vector<double>{2.0, ranges[1].default_value}));
}

TEST(ContextSetsTest, OdeEvalOutCoversBothTails) {
  const Pairs set = SetOf("ode", ContextSetKind::kEvalOut);
  EXPECT_EQ(set.front().first, -10.0);
  EXPECT_EQ(set.back().first, 10.0);
  int c1_low = 0, c1_high = 0;
  for (const auto& [c0, c1] : set) {
    EXPECT_TRUE(c0 <= -5.1 || c0 >= 5.1) << c0;
    (c1 < 0 ? c1_low : c1_high) += 1;
  }
  EXPECT_GT(c1_low, 0);
  EXPECT_GT(c1_high, 0);
}

// Table 1 of the paper: train in [lo, hi], eval-in in (lo, hi), eval-out in
// [out_lo, lo) U (hi, out_hi]; action factors take both values in every set.
struct TableRow {
  const char* env;
  double lo[2], hi[2], out_lo[2], out_hi[2];
  bool listed[2];
};

class ContextSetsTableTest : public ::testing::TestWithParam<TableRow> {};

TEST_P(ContextSetsTableTest, SetsLieInTheirTable1Ranges) {
  const TableRow& row = GetParam();
  for (ContextSetKind kind : kAllContextSetKinds) {
    ASSERT_OK_AND_ASSIGN(std::vector<Context> set, MakeContextSet(row.env, kind));
    ASSERT_EQ(set.size(), 20u);
    for (int p = 0; p < 2; ++p) {
      std::vector<double> seen;
      for (const Context& c : set) {
        const double v = c.values[static_cast<size_t>(p)].second;
        seen.push_back(v);
        if (row.listed[p]) {
          EXPECT_TRUE(v == -1.0 || v == 1.0) << row.env << " " << v;
        } else if (kind == ContextSetKind::kTrain) {
          EXPECT_TRUE(row.lo[p] <= v && v <= row.hi[p]) << row.env << " train " << v;
        } else if (kind == ContextSetKind::kEvalIn) {
          EXPECT_TRUE(row.lo[p] < v && v < row.hi[p]) << row.env << " eval_in " << v;
        } else {
          EXPECT_TRUE((row.out_lo[p] <= v && v < row.lo[p]) ||
                      (row.hi[p] < v && v <= row.out_hi[p]))
              << row.env << " eval_out " << v;
        }
      }
      if (row.listed[p]) {
        EXPECT_THAT(seen, ::testing::Contains(-1.0)) << row.env;
        EXPECT_THAT(seen, ::testing::Contains(1.0)) << row.env;
      } else {
        // the sets span their ranges: both ends are hit (the picks include the first and last
        // element of the sorted product)
        EXPECT_LT(*std::min_element(seen.begin(), seen.end()),
                  *std::max_element(seen.begin(), seen.end()));
      }
    }
    for (size_t i = 1; i < set.size(); ++i) {
      EXPECT_LE(set[i - 1].values[0].second, set[i].values[0].second) << "sorted by ctx 1";
    }
  }
}

// walker gravity uses the code's ranges, [4.91, 14.71] / [0.98, 19.62] (see the header);
// the paper's Table 1 rounds them to [4.9, 14.7] / [1.0, 19.6].
INSTANTIATE_TEST_SUITE_P(
    Table1, ContextSetsTableTest,
    ::testing::Values(
        TableRow{"di", {0.5, 0}, {1.5, 0}, {0.1, 0}, {2.0, 0}, {false, true}},
        TableRow{"di_friction", {0.5, 0.5}, {1.5, 1.5}, {0.1, 0.1}, {2.0, 2.0}, {false, false}},
        TableRow{"ode", {-5, -5}, {5, 5}, {-10, -10}, {10, 10}, {false, false}},
        TableRow{"cartpole", {0.3, 0}, {0.85, 0}, {0.1, 0}, {2.0, 0}, {false, true}},
        TableRow{"ball_in_cup", {8, 0.24}, {12, 0.36}, {1, 0.1}, {20, 0.5}, {false, false}},
        TableRow{"walker", {4.91, 0.5}, {14.71, 1.5}, {0.98, 0.1}, {19.62, 2.0}, {false, false}},
        // not in Table 1: the later release's reachers, cheetah, walker2d and hopper
        TableRow{"reacher_easy", {0.8, 0}, {1.2, 0}, {0.4, 0}, {1.6, 0}, {false, true}},
        TableRow{"reacher_hard", {0.8, 0}, {1.2, 0}, {0.4, 0}, {1.6, 0}, {false, true}},
        TableRow{"cheetah_run", {0.8, 0}, {1.2, 0}, {0.4, 0}, {1.6, 0}, {false, true}},
        TableRow{"walker2d", {4.91, 0.5}, {14.71, 1.5}, {0.98, 0.1}, {19.62, 2.0}, {false, false}},
        TableRow{"hopper", {4.91, 0.5}, {14.71, 1.5}, {0.98, 0.1}, {19.62, 2.0}, {false, false}}),
    [](const ::testing::TestParamInfo<TableRow>& param_info) {
      return std::string(param_info.param.env);
    });

TEST(ContextSetsTest, WalkerGravityUsesTheCodesRangesNotTheRoundedTable) {
  const Pairs out = SetOf("walker", ContextSetKind::kEvalOut);
  EXPECT_EQ(out.front().first, 0.98);  // Table 1 prints 1.0
  EXPECT_EQ(out.back().first, 19.62);  // Table 1 prints 19.6
}

TEST(ContextSetsTest, SetsAreSeedIndependentAndDistinct) {
  for (const std::string& env : ContextSetEnvNames()) {
    const Pairs train = SetOf(env, ContextSetKind::kTrain);
    EXPECT_EQ(train, SetOf(env, ContextSetKind::kTrain)) << env;
    EXPECT_NE(train, SetOf(env, ContextSetKind::kEvalIn)) << env;
    EXPECT_NE(train, SetOf(env, ContextSetKind::kEvalOut)) << env;
    for (size_t i = 1; i < train.size(); ++i) EXPECT_NE(train[i - 1], train[i]) << env;
  }
}

TEST(ContextSetsTest, TheMujocoEnvsAreTheDmControlTasks) {
  std::vector<std::string> mujoco;
  for (const std::string& env : ContextSetEnvNames()) {
    if (IsMujocoEnv(env)) mujoco.push_back(env);
  }
  EXPECT_EQ(mujoco,
            (std::vector<std::string>{"ball_in_cup", "cartpole", "cheetah_run", "hopper",
                                      "reacher_easy", "reacher_hard", "walker", "walker2d"}));
  EXPECT_FALSE(IsMujocoEnv("Cartpole"));
}

TEST(ContextSetsTest, ContextsNameParametersInTableOrder) {
  ASSERT_OK_AND_ASSIGN(std::vector<Context> set, MakeContextSet("walker", ContextSetKind::kTrain));
  EXPECT_EQ(set[0].ToString(), "gravity=4.91,actuator_strength=0.5");
}

TEST(ContextSetsTest, UnknownEnvAndBadCountsAreErrors) {
  EXPECT_THAT(MakeContextSet("walkr", ContextSetKind::kTrain),
              StatusIs(absl::StatusCode::kNotFound,
                       ::testing::AllOf(HasSubstr("walkr"), HasSubstr("walker"))));
  EXPECT_THAT(MakeContextSet("di", ContextSetKind::kTrain, 0),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("num_instances")));
  EXPECT_THAT(ParseContextSetKind("eval"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("eval_in")));
  ASSERT_OK_AND_ASSIGN(ContextSetKind kind, ParseContextSetKind("eval_out"));
  EXPECT_EQ(kind, ContextSetKind::kEvalOut);
}

TEST(ContextSetsTest, SmallProductsRepeatInOrderAsTheReference) {
  // 100 instances from a 100-element product pick every element once; 250 repeat each twice
  // and then the first 50 again (np.repeat + np.arange(remainder))
  ASSERT_OK_AND_ASSIGN(std::vector<Context> all, MakeContextSet("di", ContextSetKind::kTrain, 100));
  for (size_t i = 1; i < all.size(); ++i) EXPECT_NE(AsPairs({all[i - 1]}), AsPairs({all[i]}));
  ASSERT_OK_AND_ASSIGN(std::vector<Context> more,
                       MakeContextSet("di", ContextSetKind::kTrain, 250));
  ASSERT_EQ(more.size(), 250u);
  EXPECT_EQ(AsPairs({more[0]}), AsPairs({more[1]}));
  EXPECT_EQ(AsPairs({more[2]}), AsPairs({all[1]}));
  EXPECT_EQ(AsPairs({more[200]}), AsPairs({all[0]}));
  EXPECT_EQ(AsPairs({more[249]}), AsPairs({all[49]}));
}

TEST(NumpyTest, LinspaceHitsBothEndsExactly) {
  const std::vector<double> y = numpy::Linspace(0.1, 0.49, 25);
  EXPECT_EQ(y.front(), 0.1);
  EXPECT_EQ(y.back(), 0.49);
  EXPECT_EQ(y[1], 0.01625 + 0.1);  // 1 * step + start, as numpy
  EXPECT_THAT(numpy::Linspace(2.0, 2.0, 3), ElementsAre(2.0, 2.0, 2.0));
  EXPECT_THAT(numpy::Linspace(3.0, 7.0, 1), ElementsAre(3.0));
}

TEST(NumpyTest, Round4RoundsTheBinaryProductHalfToEven) {
  EXPECT_EQ(numpy::Round4(0.12345678), 0.1235);
  EXPECT_EQ(numpy::Round4(-2.34694), -2.3469);
  // exact binary ties (x * 1e4 = k + 0.5 exactly) go to the even k
  EXPECT_EQ(numpy::Round4(0.00005), 0.0);  // 0.00005 * 1e4 == 0.5 in binary
  EXPECT_EQ(numpy::Round4(2.5 / 10000.0), 0.0002);
  EXPECT_EQ(numpy::Round4(3.5 / 10000.0), 0.0004);
}

TEST(NumpyTest, EquidistantIndicesTruncate) {
  EXPECT_THAT(numpy::EquidistantIndices(100, 5), ElementsAre(0, 24, 49, 74, 99));
  EXPECT_THAT(numpy::EquidistantIndices(1, 3), ElementsAre(0, 0, 0));
}

}  // namespace
}  // namespace ctxrl::envs
