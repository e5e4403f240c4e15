// File: base/status_matchers.h (testonly)
//
// GoogleMock matchers for absl::Status and absl::StatusOr<T>:
//
//   EXPECT_THAT(Parse(text), IsOk());
//   EXPECT_THAT(MakeEnv("cartpol"), StatusIs(absl::StatusCode::kNotFound, HasSubstr("cartpol")));
//   ASSERT_OK_AND_ASSIGN(auto env, MakeEnv("cartpole"));
#ifndef CTXRL_BASE_STATUS_MATCHERS_H_
#define CTXRL_BASE_STATUS_MATCHERS_H_

#include <ostream>
#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::testing {
namespace internal {

inline const absl::Status& GetStatus(const absl::Status& status) { return status; }
template <typename T>
const absl::Status& GetStatus(const absl::StatusOr<T>& status_or) {
  return status_or.status();
}

}  // namespace internal

MATCHER(IsOk, "is OK") {
  const absl::Status& status = internal::GetStatus(arg);
  if (!status.ok()) *result_listener << "status is " << status.ToString();
  return status.ok();
}

MATCHER_P2(StatusIs, code, message_matcher,
           "has code " + absl::StatusCodeToString(code) + " and a matching message") {
  const absl::Status& status = internal::GetStatus(arg);
  *result_listener << "status is " << status.ToString();
  return status.code() == code &&
         ::testing::ExplainMatchResult(message_matcher, std::string(status.message()),
                                       result_listener);
}

}  // namespace ctxrl::testing

#define CTXRL_INTERNAL_ASSERT_OK_AND_ASSIGN(statusor, lhs, rexpr)     \
  auto statusor = (rexpr);                                            \
  ASSERT_TRUE(statusor.ok()) << statusor.status().ToString();         \
  lhs = std::move(statusor).value()

#define ASSERT_OK_AND_ASSIGN(lhs, rexpr)                                                   \
  CTXRL_INTERNAL_ASSERT_OK_AND_ASSIGN(CTXRL_INTERNAL_MATCHER_CONCAT(statusor_, __LINE__), \
                                      lhs, rexpr)
#define CTXRL_INTERNAL_MATCHER_CONCAT_INNER(a, b) a##b
#define CTXRL_INTERNAL_MATCHER_CONCAT(a, b) CTXRL_INTERNAL_MATCHER_CONCAT_INNER(a, b)

#define EXPECT_OK(expr) EXPECT_THAT((expr), ::ctxrl::testing::IsOk())
#define ASSERT_OK(expr) ASSERT_THAT((expr), ::ctxrl::testing::IsOk())

#endif  // CTXRL_BASE_STATUS_MATCHERS_H_
