#include "contextual/method_config.h"

#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::contextual {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::HasSubstr;

TEST(MethodConfigTest, DefaultsAreTheReferenceAdapterAndMinMaxScaling) {
  const MethodConfig config;
  EXPECT_OK(ValidateMethodConfig(config));
  EXPECT_EQ(config.context_scaling(), CONTEXT_SCALING_MIN_MAX);
  EXPECT_EQ(config.adapter().bottleneck(), 32);
  EXPECT_EQ(HypernetworkHiddenSizes(config.adapter()), (std::vector<int64_t>{64, 64}));
}

TEST(MethodConfigTest, BadValuesNameTheField) {
  EXPECT_THAT(ParseMethodConfig("name: 'da' adapter { bottleneck: 0 }").status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("MethodConfig.adapter.bottleneck = 0; expected > 0")));
  EXPECT_THAT(
      ParseMethodConfig("adapter { hypernetwork_hidden_sizes: [64, -1] }").status(),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("hypernetwork_hidden_sizes[1] = -1")));
  EXPECT_THAT(ParseMethodConfig("context_scaling: CONTEXT_SCALING_UNSPECIFIED").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("context_scaling")));
  EXPECT_THAT(ParseMethodConfig("nmae: 'x'").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("line 1")));
}

TEST(MethodConfigTest, RunConfigsValidateTheirSacConfigToo) {
  ASSERT_OK_AND_ASSIGN(RunConfig config,
                       ParseRunConfig("sac { critic_learning_rate: 1e-3 } method { name: 'da' }"));
  EXPECT_EQ(config.sac().critic_learning_rate(), 1e-3);
  EXPECT_EQ(config.method().name(), "da");
  EXPECT_THAT(ParseRunConfig("sac { tau: 3 }").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("SacConfig.tau = 3")));
}

}  // namespace
}  // namespace ctxrl::contextual
