// Learning test: the recurrent Amago agent (rl/amago/), which never sees the context, solves DI
// beyond what any context-unaware memoryless policy can (tests/di_learning.h: one actuator sign
// at most, an AER below ~50). It can only do that by reading its own history: how the velocity
// answered its previous actions tells it the sign. Its GRU backbone is trained only by the actor
// and critic losses.
//
// Sized for CI: AMAGO-1's agent (rl/amago/presets/amago1.pbtxt: scalar critics with PopArt,
// DPG plus filtered BC) with two critics (AMAGO: 4), a backbone of one GRU layer of 64 (paper: two
// of 256), 64-wide heads, discounts {0.9, 0.99} beside the acting 0.999, learning rate 1e-3 and
// exploration annealed over 10 000 steps; the paper's window K = 24 and its 20 training contexts,
// one sequence of K + 1 transitions per context per update, 2 000 random vector steps, 50 000
// updates (paper 100 000), evaluated every 5 000 steps and scored as the protocol scores a run
// (the better of its last two evaluations), seed 0.
//
// Measured, seed 0, train-set AER at 40k / 45k / 50k / 55k / 70k steps: 27.7 / 69.4 / 75.3 /
// 80.4 / 79.7, so the score at 50 000 is 75.3 / 72.2 / 62.0 (train / eval-in / eval-out). The
// 70 000-update run this test trained until 2026-12-24 took 370 s in an AMD EPYC's CI, over
// the ~5 minutes a learning test may take; the budget is a prefix of that run (nothing in it
// depends on total_steps), so its curve is the same to 50 000.
// With the four critics of AMAGO's default (AMD EPYC, train set at 50k / 60k / 65k / 70k / 80k):
// seed 0 30.2 / 50.1 / 69.7 / 73.3 / 76.5, seed 1 24.9 / 71.6 / 76.5 / 78.2 / 80.6, seed 2 15.6 /
// 17.6 / 24.9 / 40.2 / 41.4 (one actuator sign so far), and the run took 736 s in that machine's
// CI (about 45 minutes at the Xeon's speed). At such budgets the outcome is bimodal by seed, as
// for the context methods (di_learning.h); a majority of seeds would cost two or three of these
// runs, so the test trains seed 0 alone.
// DR at the same settings (README's DR settings), seed 0, at 50k / 60k / 65k / 70k / 80k: 0.0 /
// 4.1 / 0.8 / 23.6 / 14.9, never above 23.6 in 80 000 steps. Paper (Table 2, 100 000 steps):
// Amago 60, DR 22. Amago finds DI's sparse goal late (AER at most 5.2 by 30 000 steps); with the
// window cut to K = 8 (a third of the positions per update) it had not found it by 55 000 steps
// (seed 0) and 65 000 (seed 1).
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
  contextual::MethodConfig overrides;
  ASSERT_OK(ParseTextProto(kCiSizedAgent, "MethodConfig", &overrides));
  MergeOverrides(overrides, config.mutable_method());
  ASSERT_OK_AND_ASSIGN(rl::AgentFactory make_agent,
                       contextual::MakeAgentFactory(config.method()));
  rl::TrainerOptions options;
  options.env = "di";
  options.config = config.sac();
  options.config.set_learning_starts(2000);
  options.config.set_total_steps(50000);
  options.config.set_eval_every(5000);
  options.config.set_eval_episodes(2);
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
