#include "envs/registry.h"

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "base/status_matchers.h"
#include "envs/env.h"
#include "envs/fake_env.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::envs {
namespace {

using ::ctxrl::testing::IsOk;
using ::ctxrl::testing::StatusIs;
using ::testing::AllOf;
using ::testing::Contains;
using ::testing::HasSubstr;

absl::StatusOr<std::unique_ptr<Env>> MakeFake() {
  FakeEnvOptions options;
  options.name = "registry_test_fake";
  return std::make_unique<FakeEnv>(options);
}

CTXRL_REGISTER_ENV("registry_test_fake", MakeFake);

TEST(RegistryTest, MacroRegistrationIsVisible) {
  EXPECT_THAT(RegisteredNames(), Contains("registry_test_fake"));
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Env> env, MakeEnv("registry_test_fake"));
  EXPECT_EQ(env->spec().name, "registry_test_fake");
}

TEST(RegistryTest, EachCallBuildsAFreshInstance) {
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Env> a, MakeEnv("registry_test_fake"));
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Env> b, MakeEnv("registry_test_fake"));
  EXPECT_NE(a.get(), b.get());
}

TEST(RegistryTest, UnknownNameIsNotFoundAndListsKnownNames) {
  EXPECT_THAT(MakeEnv("registry_test_fak"),
              StatusIs(absl::StatusCode::kNotFound,
                       AllOf(HasSubstr("'registry_test_fak'"), HasSubstr("registry_test_fake"))));
}

TEST(RegistryTest, RejectsDuplicateAndEmptyNames) {
  EXPECT_THAT(RegisterEnv("registry_test_fake", MakeFake),
              StatusIs(absl::StatusCode::kAlreadyExists, HasSubstr("registry_test_fake")));
  EXPECT_THAT(RegisterEnv("", MakeFake),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("empty")));
  EXPECT_THAT(RegisterEnv("null_factory", nullptr),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("null_factory")));
}

TEST(RegistryTest, NamesAreSortedAndFactoryErrorsPassThrough) {
  ASSERT_THAT(RegisterEnv("a_failing_env",
                          []() -> absl::StatusOr<std::unique_ptr<Env>> {
                            return absl::UnavailableError("model file missing");
                          }),
              IsOk());
  const std::vector<std::string> names = RegisteredNames();
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  EXPECT_EQ(names.front(), "a_failing_env");
  EXPECT_THAT(MakeEnv("a_failing_env"),
              StatusIs(absl::StatusCode::kUnavailable, HasSubstr("model file missing")));
}

TEST(RegistryTest, NullEnvFromFactoryIsInternal) {
  ASSERT_THAT(
      RegisterEnv("null_env",
                  []() -> absl::StatusOr<std::unique_ptr<Env>> { return std::unique_ptr<Env>(); }),
      IsOk());
  EXPECT_THAT(MakeEnv("null_env"), StatusIs(absl::StatusCode::kInternal, HasSubstr("null_env")));
}

}  // namespace
}  // namespace ctxrl::envs
