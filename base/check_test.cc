#include "base/check.h"

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "base/status_macros.h"
#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl {
namespace {

using ::ctxrl::testing::IsOk;
using ::ctxrl::testing::StatusIs;
using ::testing::HasSubstr;

TEST(CheckTest, PassingCheckDoesNotEvaluateMessage) {
  int evaluated = 0;
  auto side_effect = [&] { return ++evaluated; };
  CTXRL_CHECK(true) << side_effect();
  CTXRL_CHECK_EQ(2, 2) << side_effect();
  EXPECT_EQ(evaluated, 0);
}

TEST(CheckDeathTest, FailingCheckNamesValuesAndMessage) {
  const int rows = 3, cols = 4;
  EXPECT_DEATH(CTXRL_CHECK_EQ(rows, cols) << "MatMul: lhs [2,3] rhs [4,5]",
               "rows == cols.*\\(3 == 4\\).*MatMul: lhs \\[2,3\\] rhs \\[4,5\\]");
  EXPECT_DEATH(CTXRL_CHECK(rows > cols) << "why", "CHECK failed: rows > cols why");
}

absl::StatusOr<int> ParsePositive(int x) {
  if (x <= 0) return absl::InvalidArgumentError("x must be positive");
  return x;
}

absl::StatusOr<int> DoubleIt(int x) {
  CTXRL_ASSIGN_OR_RETURN(int value, ParsePositive(x));
  return 2 * value;
}

absl::Status Validate(int x) {
  CTXRL_RETURN_IF_ERROR(ParsePositive(x).status());
  return absl::OkStatus();
}

TEST(StatusMacrosTest, PropagateErrorsAndValues) {
  EXPECT_THAT(DoubleIt(4), IsOk());
  EXPECT_EQ(*DoubleIt(4), 8);
  EXPECT_THAT(DoubleIt(-1), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("positive")));
  EXPECT_THAT(Validate(3), IsOk());
  EXPECT_THAT(Validate(0), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("positive")));
}

TEST(StatusMatchersTest, AssertOkAndAssignUnwraps) {
  ASSERT_OK_AND_ASSIGN(int value, DoubleIt(5));
  EXPECT_EQ(value, 10);
  EXPECT_OK(Validate(1));
}

}  // namespace
}  // namespace ctxrl
