#include "rl/sac_config.h"

#include "base/text_proto.h"
#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::rl {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::HasSubstr;

TEST(SacConfigTest, DefaultsFollowThePaper) {
  const SacConfig config;
  EXPECT_OK(ValidateSacConfig(config));
  EXPECT_EQ(HiddenSizes(config), (std::vector<int64_t>{256, 256}));
  EXPECT_EQ(config.discount(), 0.99);
  EXPECT_EQ(config.tau(), 0.005);
  EXPECT_EQ(config.actor_learning_rate(), 3e-4);
  EXPECT_EQ(config.critic_learning_rate(), 3e-4);
  EXPECT_EQ(config.alpha_learning_rate(), 3e-4);
  EXPECT_EQ(config.initial_log_alpha(), 0.0);
  EXPECT_EQ(config.policy_frequency(), 2);
  EXPECT_FALSE(config.has_target_entropy());
}

TEST(SacConfigTest, ParsesTextFormat) {
  ASSERT_OK_AND_ASSIGN(SacConfig config, ParseSacConfig(R"pb(
                         hidden_sizes: [ 64, 32 ]
                         critic_learning_rate: 1e-3
                         autotune_alpha: false
                       )pb"));
  EXPECT_EQ(HiddenSizes(config), (std::vector<int64_t>{64, 32}));
  EXPECT_EQ(config.critic_learning_rate(), 1e-3);
  EXPECT_FALSE(config.autotune_alpha());
  // round trip through the printer
  ASSERT_OK_AND_ASSIGN(SacConfig again, ParseSacConfig(TextProtoString(config)));
  EXPECT_EQ(again.SerializeAsString(), config.SerializeAsString());
}

TEST(SacConfigTest, RejectsUnknownFieldsNamingThem) {
  EXPECT_THAT(ParseSacConfig("taus: 0.1").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("taus")));
  EXPECT_THAT(ParseSacConfig("tau: ").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("line 1")));
}

TEST(SacConfigTest, ValidationNamesTheFieldAndValue) {
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"tau: 1.5", "SacConfig.tau = 1.5; expected in (0, 1]"},
      {"tau: 0", "SacConfig.tau = 0"},
      {"discount: -0.1", "SacConfig.discount = -0.1"},
      {"hidden_sizes: [256, 0]", "SacConfig.hidden_sizes[1] = 0"},
      {"log_std_max: -6", "SacConfig.log_std_max = -6"},
      {"policy_frequency: 0", "SacConfig.policy_frequency = 0"},
      {"fixed_alpha: 0", "SacConfig.fixed_alpha = 0"},
      {"actor_learning_rate: 0", "SacConfig.actor_learning_rate = 0"},
      {"critic_learning_rate: -1", "SacConfig.critic_learning_rate = -1"},
      {"alpha_learning_rate: inf", "SacConfig.alpha_learning_rate = inf"},
      {"target_network_frequency: 0", "SacConfig.target_network_frequency = 0"},
  };
  for (const Case& c : cases) {
    EXPECT_THAT(ParseSacConfig(c.text).status(),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(c.message)))
        << c.text;
  }
}

TEST(SacConfigTest, TheScheduleIsNoLongerItsOwn) {
  // moved to rl/trainer_config.proto; contextual/run_config.h converts old texts
  EXPECT_THAT(ParseSacConfig("total_steps: 10").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("total_steps")));
}

}  // namespace
}  // namespace ctxrl::rl
