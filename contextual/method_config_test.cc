#include "contextual/method_config.h"

#include <string>

#include "absl/strings/str_cat.h"
#include "base/file_io.h"
#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::contextual {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::AllOf;
using ::testing::HasSubstr;

TEST(MethodConfigTest, DefaultsAreTheReferenceAdapterAndMinMaxScaling) {
  const MethodConfig config;
  EXPECT_OK(ValidateMethodConfig(config));
  EXPECT_EQ(config.context_scaling(), CONTEXT_SCALING_MIN_MAX);
  EXPECT_EQ(config.adapter().bottleneck(), 32);
  EXPECT_EQ(HypernetworkHiddenSizes(config.adapter()), (std::vector<int64_t>{64, 64}));
}

TEST(MethodConfigTest, BadValuesNameTheField) {
  EXPECT_THAT(ParseMethodConfig("adapter { bottleneck: 0 }").status(),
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

TEST(MethodConfigTest, EncoderValuesOutOfRangeNameTheField) {
  const struct {
    const char* text;
    const char* message;
  } cases[] = {
      {"encoder { window: -1 }", "encoder.window = -1"},
      {"encoder { subset_fraction: 0 }", "encoder.subset_fraction = 0"},
      {"encoder { mask_rate: 1 }", "encoder.mask_rate = 1; expected in [0, 1)"},
      {"encoder { z_dim: 6 }",
       "encoder.z_dim = 6; expected a multiple of encoder.simnorm_group = 4"},
      {"encoder { output_norm: NORM_WINDOW_NORM }", "encoder.output_norm = NORM_WINDOW_NORM"},
      {"encoder { input_norm: NORM_UNSPECIFIED }", "encoder.input_norm"},
      {"encoder { lstm_hidden: 0 }", "encoder.lstm_hidden = 0"},
      {"dynamics { hidden_sizes: [256, 0] }", "dynamics.hidden_sizes[1] = 0"},
      {"dynamics { consumer_hypernetwork_tau: 0 }",
       "dynamics.consumer_hypernetwork_tau = 0; expected in (0, 1]"},
      {"dynamics { consumer_hypernetwork_tau: 1.5 }", "dynamics.consumer_hypernetwork_tau = 1.5"},
      {"context_use: CONTEXT_USE_UNSPECIFIED", "context_use"},
  };
  for (const auto& c : cases) {
    EXPECT_THAT(ParseMethodConfig(c.text).status(),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(c.message)))
        << c.text;
  }
  // a z that SimNorm cannot group is fine without SimNorm
  EXPECT_OK(ParseMethodConfig("encoder { z_dim: 6 output_norm: NORM_AVG_L1 }").status());
}

TEST(MethodConfigTest, ItsSacConfigIsValidatedToo) {
  ASSERT_OK_AND_ASSIGN(MethodConfig config, ParseMethodConfig("sac { critic_learning_rate: 1e-3 }"));
  EXPECT_EQ(config.sac().critic_learning_rate(), 1e-3);
  EXPECT_THAT(ParseMethodConfig("sac { tau: 3 }").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("SacConfig.tau = 3")));
}

}  // namespace
}  // namespace ctxrl::contextual
