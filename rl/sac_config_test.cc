#include "rl/sac_config.h"

#include "base/file_io.h"
#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::rl {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::HasSubstr;

TEST(SacConfigTest, DefaultsFollowThePaperAndTheReferenceSchedule) {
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
  EXPECT_EQ(config.num_train_envs() * config.batch_per_context(), 240);
  EXPECT_EQ(config.learning_starts(), 5000);
  EXPECT_EQ(config.eval_episodes(), 10);
  EXPECT_FALSE(config.terminal_on_truncation());
  EXPECT_FALSE(config.has_target_entropy());
}

TEST(SacConfigTest, ParsesTextFormat) {
  ASSERT_OK_AND_ASSIGN(SacConfig config, ParseSacConfig(R"pb(
                         hidden_sizes: [ 64, 32 ]
                         critic_learning_rate: 1e-3
                         terminal_on_truncation: true
                       )pb"));
  EXPECT_EQ(HiddenSizes(config), (std::vector<int64_t>{64, 32}));
  EXPECT_EQ(config.critic_learning_rate(), 1e-3);
  EXPECT_TRUE(config.terminal_on_truncation());
  // round trip through the printer
  ASSERT_OK_AND_ASSIGN(SacConfig again, ParseSacConfig(SacConfigToText(config)));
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
      {"num_train_envs: 21", "SacConfig.num_train_envs = 21"},
      {"buffer_capacity: 10", "SacConfig.buffer_capacity = 10"},
      {"batch_per_context: 0", "SacConfig.batch_per_context = 0"},
      {"learning_starts: 0", "SacConfig.learning_starts = 0"},
      {"total_steps: -5", "SacConfig.total_steps = -5"},
      {"eval_every: 0", "SacConfig.eval_every = 0"},
      {"eval_episodes: 0", "SacConfig.eval_episodes = 0"},
      {"eval_side_by_side: 11",
       "SacConfig.eval_side_by_side = 11; expected in [0, eval_episodes = 10]"},
      {"eval_side_by_side: -1", "SacConfig.eval_side_by_side = -1"},
      {"env_threads: 0", "SacConfig.env_threads = 0"},
      {"target_network_frequency: 0", "SacConfig.target_network_frequency = 0"},
  };
  for (const Case& c : cases) {
    EXPECT_THAT(ParseSacConfig(c.text).status(),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(c.message)))
        << c.text;
  }
}

TEST(SacConfigTest, ReferenceCodePresetParsesValidatesAndDiffersFromThePaper) {
  ASSERT_OK_AND_ASSIGN(const std::string text, ReadFile("rl/presets/reference_code.pbtxt"));
  ASSERT_OK_AND_ASSIGN(const SacConfig preset, ParseSacConfig(text));
  EXPECT_OK(ValidateSacConfig(preset));
  const SacConfig paper;
  EXPECT_EQ(preset.critic_learning_rate(), 1e-3);
  EXPECT_EQ(paper.critic_learning_rate(), 3e-4);
  EXPECT_TRUE(preset.terminal_on_truncation());
  EXPECT_FALSE(paper.terminal_on_truncation());
  EXPECT_EQ(preset.actor_learning_rate(), paper.actor_learning_rate());
}

TEST(SacConfigTest, WithoutExecutionFieldsDropsJustThemAtAnyDepth) {
  const std::string run = "sac {\n  tau: 0.5\n  gemm_threads: 2\n  env_threads: 3\n}\n"
                          "method {\n  compiled_updates: false\n  name: \"x\"\n}\n";
  EXPECT_EQ(WithoutExecutionFields(run), "sac {\n  tau: 0.5\n}\nmethod {\n  name: \"x\"\n}\n");
  SacConfig a, b;
  a.set_gemm_threads(2);
  EXPECT_EQ(WithoutExecutionFields(SacConfigToText(a)), WithoutExecutionFields(SacConfigToText(b)));
  b.set_tau(0.5);
  EXPECT_NE(WithoutExecutionFields(SacConfigToText(a)), WithoutExecutionFields(SacConfigToText(b)));
}

}  // namespace
}  // namespace ctxrl::rl
