// Learning test: the recurrent Amago agent (rl/amago/), which never sees the context, scores on
// DI's training set beyond what any context-unaware memoryless policy can reach
// (tests/di_learning.h). It can only do so by reading the actuator's sign off its own history
// (how the velocity answered its actions), with a GRU backbone trained by the actor and critic
// losses alone.
// Budget: AMAGO-1's agent at CI size (two critics, one GRU layer of 64, 64-wide heads, window
// K = 24), 2 000 random vector steps, then 50 000 updates, seed 0 alone: the paper's sizes, or a
// majority of seeds, would not fit the time CI gives a learning test.
// Measurements and the history of its budget: docs/learning_tests.md
#include <cstdio>
#include <string>

#include "base/status_matchers.h"
#include "base/text_proto.h"
#include "contextual/method_config.pb.h"
#include "contextual/registry.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "rl/agent.h"
#include "rl/trainer.h"
#include "tests/di_learning.h"

namespace ctxrl {
namespace {

constexpr char kCiSizedAgent[] = R"pb(
  amago {
    critic_kind: CRITIC_KIND_SCALAR_POPART
    subset_reduction: SUBSET_REDUCTION_MIN
    online_coeff: 1
    offline_coeff: 0.1
    num_actions_for_value: 1
    tstep_hidden_sizes: 128
    tstep_output_dim: 64
    gru_layers: 1
    gru_hidden: 64
    state_dim: 64
    actor_hidden_sizes: [64, 64]
    critic_hidden_sizes: [64, 64]
    gammas: [0.9, 0.99]
    eps_anneal_steps: 10000
    learning_rate: 1e-3
    num_critics: 2
  }
)pb";

TEST(AmagoLearnsDiTest, SolvesBothActuatorSignsFromItsHistoryAlone) {
  ASSERT_OK_AND_ASSIGN(contextual::RunConfig config, contextual::MethodPreset("amago"));
  contextual::RunConfig overrides;
  ASSERT_OK(ParseTextProto(kCiSizedAgent, "RunConfig", &overrides));
  MergeOverrides(overrides, &config);
  ASSERT_OK_AND_ASSIGN(rl::AgentFactory make_agent, contextual::MakeAgentFactory(config));
  rl::TrainerOptions options;
  options.env = "di";
  options.schedule = config.schedule();
  options.schedule.set_learning_starts(2000);
  options.schedule.set_total_steps(50000);
  options.evaluation.set_every(5000);
  options.evaluation.set_episodes(2);
  options.make_agent = make_agent;
  options.config_text = TextProtoString(config);
  options.seed = 0;
  options.show_progress = false;
  ASSERT_OK_AND_ASSIGN(results::RunResult result, rl::Train(options));
  std::printf("%s", rl::ResultTable(result).c_str());
  EXPECT_GT(ctxrl::testing::Score(result, results::CONTEXT_SET_TRAIN),
            ctxrl::testing::kBeyondAnyUnawarePolicy);
}

}  // namespace
}  // namespace ctxrl
