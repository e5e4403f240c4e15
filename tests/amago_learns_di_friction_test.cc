// Learning test: the recurrent Amago agent (rl/amago/) learns DI-friction end to end — its GRU
// backbone trained only by its actor and critic losses — as fast as SAC does
// (tests/sac_learns_di_friction_test.cc: 80.2 at 25 000 steps).
//
// Sized for CI: AMAGO-1's agent (rl/amago/presets/amago1.pbtxt: scalar critics with PopArt,
// DPG plus filtered BC), a backbone of one GRU layer of 64 (paper: two of 256), 64-wide heads,
// discounts {0.9, 0.99, 0.999}, learning rate 1e-3 and exploration annealed over 10 000 steps;
// the paper's 20 training contexts, one sequence of K + 1 = 25 transitions per context per
// update, 2 000 random vector steps, 20 000 updates, seed 0.
//
// Measured (AMD EPYC, seed 0, evaluating every 5 000 steps): 81.6 / 81.1 / 71.0 (train / eval-in
// / eval-out) at 20 000 steps, from 0.3 at 15 000. AMAGO-2's agent (the `amago` preset's
// default: filtered BC alone) at the same size had not found the goal by 25 000 steps (0.4).
// On DI, where only a policy that reads its history can beat DR, the same agent had not found
// the goal by 30 000 steps (0.8 / 0.8 / 0.9; DR 0.0 / 0.1 / 0.0; 17 minutes on a loaded core):
// DI's learning test for Amago needs a budget CI does not have (the paper's 60 is at 100 000).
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
  }
)pb";

TEST(AmagoLearnsDiFrictionTest, ReachesTheGoalOnTrainingContextsWithinTheBudget) {
  ASSERT_OK_AND_ASSIGN(contextual::RunConfig config, contextual::MethodPreset("amago"));
  contextual::MethodConfig overrides;
  ASSERT_OK(ParseTextProto(kCiSizedAgent, "MethodConfig", &overrides));
  MergeOverrides(overrides, config.mutable_method());
  ASSERT_OK_AND_ASSIGN(rl::AgentFactory make_agent,
                       contextual::MakeAgentFactory(config.method()));
  rl::TrainerOptions options;
  options.env = "di_friction";
  options.config = config.sac();
  options.config.set_learning_starts(2000);
  options.config.set_total_steps(20000);
  options.config.set_eval_every(5000);
  options.config.set_eval_episodes(2);
  options.make_agent = make_agent;
  options.config_text = TextProtoString(config);
  options.evaluate_eval_sets = false;
  options.seed = 0;
  options.show_progress = false;
  ASSERT_OK_AND_ASSIGN(results::RunResult result, rl::Train(options));
  std::printf("%s", rl::ResultTable(result).c_str());
  // DI-friction returns are in [0, 100]: steps spent within 0.1 of the goal; random: ~0.3
  EXPECT_GT(ctxrl::testing::FinalAer(result, results::CONTEXT_SET_TRAIN), 50.0);
}

}  // namespace
}  // namespace ctxrl
