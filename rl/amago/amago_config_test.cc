#include "rl/amago/amago_config.h"

#include <string>
#include <vector>

#include "base/file_io.h"
#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::rl::amago {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(AmagoConfigTest, DefaultsAreAmagoTwosAndValid) {
  const AmagoConfig config;
  EXPECT_OK(ValidateAmagoConfig(config));
  EXPECT_EQ(config.traj_encoder(), TRAJ_ENCODER_GRU);
  EXPECT_EQ(config.critic_kind(), CRITIC_KIND_TWO_HOT);
  EXPECT_EQ(config.num_critics(), 4);
  EXPECT_EQ(config.num_critics_td(), 2);
  EXPECT_EQ(config.subset_reduction(), SUBSET_REDUCTION_MEAN);
  EXPECT_EQ(config.online_coeff(), 0.0);
  EXPECT_EQ(config.offline_coeff(), 1.0);
  EXPECT_EQ(config.num_actions_for_value(), 3);
  EXPECT_THAT(Gammas(config), ElementsAre(0.1, 0.9, 0.95, 0.97, 0.99, 0.995, 0.999));
  EXPECT_THAT(TstepHiddenSizes(config), ElementsAre(512, 512));
  EXPECT_THAT(CriticHiddenSizes(config), ElementsAre(256, 256));
}

TEST(AmagoConfigTest, WindowZeroTakesThePapersPerEnvWindow) {
  AmagoConfig config;
  EXPECT_EQ(AmagoWindow(config, "di"), 24);
  EXPECT_EQ(AmagoWindow(config, "ode"), 24);
  EXPECT_EQ(AmagoWindow(config, "cartpole"), 128);
  EXPECT_EQ(AmagoWindow(config, "walker"), 128);
  config.set_window(7);
  EXPECT_EQ(AmagoWindow(config, "cartpole"), 7);
}

TEST(AmagoConfigTest, OutOfRangeValuesNameTheField) {
  const auto expect_bad = [](const std::string& text, const std::string& message) {
    EXPECT_THAT(ParseAmagoConfig(text).status(),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(message)))
        << text;
  };
  // the sequence length
  expect_bad("window: -1", "AmagoConfig.window = -1; expected in [0, 1000]");
  expect_bad("window: 5000", "AmagoConfig.window = 5000");
  // the ensemble
  expect_bad("num_critics: 0", "AmagoConfig.num_critics = 0; expected in [1, 32]");
  expect_bad("num_critics: 64", "AmagoConfig.num_critics = 64");
  expect_bad("num_critics: 4 num_critics_td: 5",
             "AmagoConfig.num_critics_td = 5; expected in [1, num_critics = 4]");
  expect_bad("num_critics_td: 0", "AmagoConfig.num_critics_td = 0");
  // and the rest
  expect_bad("gammas: [0.9, 1.0]", "AmagoConfig.gammas[1] = 1; expected in [0, 1)");
  expect_bad("gamma: 1", "AmagoConfig.gamma = 1");
  expect_bad("num_bins: 1", "AmagoConfig.num_bins = 1; expected >= 2");
  expect_bad("min_return: 5 max_return: 5", "AmagoConfig.min_return = 5");
  expect_bad("tstep_hidden_sizes: [512, 0]", "AmagoConfig.tstep_hidden_sizes[1] = 0");
  expect_bad("tau: 0", "AmagoConfig.tau = 0");
  expect_bad("online_coeff: 0 offline_coeff: 0", "AmagoConfig.offline_coeff = 0");
  expect_bad("eps_end: 0.5 eps_start: 0.1", "AmagoConfig.eps_end = 0.5");
  expect_bad("num_actions_for_value: 0", "AmagoConfig.num_actions_for_value = 0");
  expect_bad("grad_clip: 0", "AmagoConfig.grad_clip = 0");
  expect_bad("traj_encoder: TRAJ_ENCODER_UNSPECIFIED", "AmagoConfig.traj_encoder");
  EXPECT_THAT(ParseAmagoConfig("num_critic: 4").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("num_critic")));
}

TEST(AmagoConfigTest, PresetsParseAndValidate) {
  for (const char* path :
       {"rl/amago/presets/amago1.pbtxt", "rl/amago/presets/reference_script.pbtxt"}) {
    ASSERT_OK_AND_ASSIGN(const std::string text, ReadFile(path));
    ASSERT_OK_AND_ASSIGN(const AmagoConfig config, ParseAmagoConfig(text));
    EXPECT_EQ(config.critic_kind(), CRITIC_KIND_SCALAR_POPART) << path;
    EXPECT_EQ(config.subset_reduction(), SUBSET_REDUCTION_MIN) << path;
  }
}

}  // namespace
}  // namespace ctxrl::rl::amago
