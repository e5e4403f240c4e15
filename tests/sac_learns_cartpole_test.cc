// Learning test: SAC (DR, i.e. no context input) learns cartpole balance under one fixed
// context (the default pole, length 0.5, actuator factor +1) within a bounded budget.
// Budget, the paper's schedule reduced to fit CI: one env, 1 000 random steps, then 30 000
// training steps of one update at batch 256, a deterministic evaluation of two episodes every
// 5 000 steps, seed 0; actor and critics of two hidden layers of 64 (Table 3: 256) with the
// reference code's critic and temperature learning rates (1e-3; the actor's 3e-4), as in the
// other learning tests. Everything else is the paper's default (autotuned alpha, tau 0.005).
// Measurements and the history of its budget: docs/learning_tests.md
#include <cstdio>
#include <string>

#include "base/status_matchers.h"
#include "envs/env.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "results/scoring.h"
#include "rl/trainer.h"

namespace ctxrl {
namespace {

constexpr int64_t kSteps = 30000;
constexpr int kNetworkWidth = 64;
// The untrained policy scores ~310 here; balancing most of the 1000 steps scores > 550.
constexpr double kRequiredReturn = 550.0;

TEST(SacLearnsCartpoleTest, BalancesTheDefaultPoleWithinTheBudget) {
  rl::TrainerOptions options;
  options.env = "cartpole";
  envs::Context context;
  context.values = {{"length", 0.5}, {"action_factor", 1.0}};
  options.train_contexts = {context};
  options.evaluate_eval_sets = false;
  options.schedule.set_batch_per_context(256);
  options.schedule.set_learning_starts(1000);
  options.schedule.set_total_steps(kSteps);
  options.evaluation.set_every(5000);
  options.sac.clear_hidden_sizes();
  for (int layer = 0; layer < 2; ++layer) options.sac.add_hidden_sizes(kNetworkWidth);
  options.sac.set_critic_learning_rate(1e-3);
  options.sac.set_alpha_learning_rate(1e-3);
  options.evaluation.set_episodes(2);
  options.seed = 0;
  options.show_progress = false;
  ASSERT_OK_AND_ASSIGN(results::RunResult result, rl::Train(options));
  ASSERT_GE(result.evaluations_size(), 2);
  const double initial = results::SetAverageReturn(result.evaluations(0).sets(0));
  const double final_return =
      results::SetAverageReturn(result.evaluations(result.evaluations_size() - 1).sets(0));
  std::printf("%s", rl::ResultTable(result).c_str());
  EXPECT_GT(final_return, kRequiredReturn) << "initial " << initial;
}

}  // namespace
}  // namespace ctxrl
