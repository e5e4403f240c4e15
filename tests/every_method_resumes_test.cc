// A run of every method, paused after an evaluation and resumed from its state, ends with the
// result and the agent (every weight, moment, stream) of the uninterrupted run, bit for bit.
// The DMA family draws masks, subsets and z samples from its own stream and keeps windows;
// Amago keeps an exploration schedule and sequence windows: all of it is in the state.
#include <string>

#include "absl/status/statusor.h"
#include "base/file_io.h"
#include "base/status_macros.h"
#include "base/status_matchers.h"
#include "base/text_proto.h"
#include "contextual/registry.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "rl/trainer.h"

namespace ctxrl::testing {
namespace {

// DI, 300 random vector steps then 60 updates, evaluations every 25 (mid-episode: DI's
// episodes are 100 steps), one evaluation episode per context.
absl::StatusOr<rl::TrainerOptions> Options(const std::string& method, const std::string& dir) {
  CTXRL_ASSIGN_OR_RETURN(contextual::RunConfig config, contextual::MethodPreset(method));
  config.mutable_schedule()->set_learning_starts(300);
  config.mutable_schedule()->set_total_steps(60);
  config.mutable_evaluation()->set_every(25);
  config.mutable_evaluation()->set_episodes(1);
  rl::TrainerOptions options;
  CTXRL_ASSIGN_OR_RETURN(options.make_agent, contextual::MakeAgentFactory(config));
  options.env = "di";
  options.schedule = config.schedule();
  options.evaluation = config.evaluation();
  options.config_text = TextProtoString(config);
  options.show_progress = false;
  options.state_path = ::testing::TempDir() + "/" + dir + "/run.state";
  options.checkpoint_path = ::testing::TempDir() + "/" + dir + "/run.checkpoint";
  return options;
}

// The result without wall time, then the final agent's checkpoint.
absl::StatusOr<std::string> Outcome(const rl::TrainerOptions& options) {
  CTXRL_ASSIGN_OR_RETURN(results::RunResult result, rl::Train(options));
  result.clear_wall_time_seconds();
  CTXRL_ASSIGN_OR_RETURN(const std::string agent, ReadFile(options.checkpoint_path));
  return result.SerializeAsString() + agent;
}

class EveryMethodResumesTest : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryMethodResumesTest, APausedRunResumesToTheUninterruptedOutcome) {
  ASSERT_OK_AND_ASSIGN(rl::TrainerOptions uninterrupted, Options(GetParam(), GetParam() + "_a"));
  uninterrupted.state_path.clear();
  ASSERT_OK_AND_ASSIGN(const std::string expected, Outcome(uninterrupted));

  ASSERT_OK_AND_ASSIGN(rl::TrainerOptions paused, Options(GetParam(), GetParam() + "_b"));
  paused.pause_at_step = 25;
  EXPECT_EQ(rl::Train(paused).status().code(), absl::StatusCode::kCancelled);
  paused.pause_at_step = -1;
  ASSERT_OK_AND_ASSIGN(const std::string resumed, Outcome(paused));
  EXPECT_TRUE(resumed == expected) << GetParam() << ": the resumed run differs";
}

INSTANTIATE_TEST_SUITE_P(AllMethods, EveryMethodResumesTest,
                         ::testing::ValuesIn(contextual::KnownAgents()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           return param_info.param;
                         });

}  // namespace
}  // namespace ctxrl::testing
