#include "envs/env.h"

#include <cmath>
#include <limits>
#include <vector>

#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::envs {
namespace {

using ::ctxrl::testing::IsOk;
using ::ctxrl::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Pair;

EnvSpec TwoParameterSpec() {
  EnvSpec spec;
  spec.name = "toy";
  spec.action = {2, {-1.0, -2.0}, {1.0, 2.0}};
  spec.context_parameters = {{"mass", 1.0, 0.0, std::numeric_limits<double>::infinity(), true, {}},
                             {"action_factor", 1.0, -1.0, 1.0, false, {-1.0, 1.0}}};
  return spec;
}

TEST(ParseContextTest, ParsesPairsInOrder) {
  ASSERT_OK_AND_ASSIGN(Context context, ParseContext(" mass = 0.5,action_factor=-1"));
  EXPECT_THAT(context.values, ElementsAre(Pair("mass", 0.5), Pair("action_factor", -1.0)));
  EXPECT_EQ(context.ToString(), "mass=0.5,action_factor=-1");
}

TEST(ParseContextTest, ToStringRoundTripsEveryDouble) {
  const Context context{{{"a", 0.1 + 0.2}, {"b", 1.0 / 3.0}, {"c", -1e-300}, {"d", 12.0}}};
  EXPECT_EQ(context.ToString(), "a=0.30000000000000004,b=0.3333333333333333,c=-1e-300,d=12");
  ASSERT_OK_AND_ASSIGN(Context parsed, ParseContext(context.ToString()));
  EXPECT_EQ(parsed.values, context.values);
}

TEST(ParseContextTest, EmptyTextIsTheEmptyContext) {
  ASSERT_OK_AND_ASSIGN(Context context, ParseContext("  "));
  EXPECT_TRUE(context.values.empty());
}

TEST(ParseContextTest, RejectsMalformedEntries) {
  EXPECT_THAT(ParseContext("mass"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("mass")));
  EXPECT_THAT(ParseContext("mass=abc"), StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
  EXPECT_THAT(ParseContext("=1"), StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
}

TEST(ValidateContextTest, NamesUnknownKeyAndKnownOnes) {
  EXPECT_THAT(ValidateContext(TwoParameterSpec(), Context{{{"masss", 1.0}}}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       ::testing::AllOf(HasSubstr("masss"), HasSubstr("mass, action_factor"))));
}

TEST(ValidateContextTest, RejectsValuesOutsideTheDomain) {
  const EnvSpec spec = TwoParameterSpec();
  EXPECT_THAT(ValidateContext(spec, Context{{{"mass", 0.0}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("mass=0")));
  EXPECT_THAT(ValidateContext(spec, Context{{{"mass", std::nan("")}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("mass")));
  EXPECT_THAT(ValidateContext(spec, Context{{{"action_factor", 0.5}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("one of {-1, 1}")));
  EXPECT_THAT(ValidateContext(spec, Context{{{"mass", 1e-9}, {"action_factor", -1.0}}}), IsOk());
}

TEST(ValidateContextTest, RejectsAKeyGivenTwice) {
  EXPECT_THAT(ValidateContext(TwoParameterSpec(), Context{{{"mass", 1.0}, {"mass", 2.0}}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("twice")));
}

TEST(CompleteContextTest, FillsDefaultsInSpecOrder) {
  ASSERT_OK_AND_ASSIGN(Context context,
                       CompleteContext(TwoParameterSpec(), Context{{{"action_factor", -1.0}}}));
  EXPECT_THAT(context.values, ElementsAre(Pair("mass", 1.0), Pair("action_factor", -1.0)));
}

TEST(ValidateActionTest, ChecksSizeAndFiniteness) {
  const EnvSpec spec = TwoParameterSpec();
  EXPECT_THAT(ValidateAction(spec, std::vector<double>{0.0, 5.0}), IsOk());
  EXPECT_THAT(ValidateAction(spec, std::vector<double>{0.0}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("expected 2")));
  EXPECT_THAT(ValidateAction(spec, std::vector<double>{0.0, std::nan("")}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("action[1]")));
  EXPECT_THAT(
      ValidateAction(spec, std::vector<double>{-std::numeric_limits<double>::infinity(), 0.0}),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("action[0]")));
}

TEST(ClipToBoundsTest, ClampsEachElementToItsOwnBounds) {
  const EnvSpec spec = TwoParameterSpec();
  std::vector<double> out(2);
  ClipToBounds(spec.action, std::vector<double>{-3.0, 3.0}, absl::MakeSpan(out));
  EXPECT_THAT(out, ElementsAre(-1.0, 2.0));
  ClipToBounds(spec.action, std::vector<double>{0.25, -1.5}, absl::MakeSpan(out));
  EXPECT_THAT(out, ElementsAre(0.25, -1.5));
}

}  // namespace
}  // namespace ctxrl::envs
