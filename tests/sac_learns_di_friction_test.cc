// Learning test: SAC (DR) on DI-friction, training on contexts of the paper's training set.
//
// Schedule: the paper's 20 training contexts and batch (12 per context = 240), reduced to fit CI
// on a loaded 2-core machine: 2000 random vector steps (paper 5000) and 25 000 training steps
// (paper 100 000), one update each; deterministic evaluation of the 20 training contexts at
// step 0 and at the end, 2 episodes each (paper 10).
//
// Learning rates: the reference code's (critic and temperature 1e-3, actor 3e-4), not Table 3's
// 3e-4 default: with 3e-4 SAC had not yet found the goal after 30 000 steps (AER 0.65 at seed
// 0), with 1e-3 it reached 80 by 25 000 (paper's DR row at 100 000 steps: 61).
//
// Measured (seed 0): AER 80.2 on the training contexts at step 25 000 (80.1 with an -O2
// build); 156 s under `bazel test` beside the cartpole test, ~5 min on a loaded machine. The
// full 100 000-step budget gives 82.4 (train) / 82.4 (eval_in) / 68.6 (eval_out).
#include <cstdio>
#include <string>

#include "base/status_matchers.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "results/scoring.h"
#include "rl/trainer.h"

namespace ctxrl {
namespace {

TEST(SacLearnsDiFrictionTest, ReachesTheGoalOnTrainingContextsWithinTheBudget) {
  rl::TrainerOptions options;
  options.env = "di_friction";
  options.config.set_num_train_envs(20);
  options.config.set_learning_starts(2000);
  options.config.set_total_steps(25000);
  options.config.set_eval_every(25000);
  options.config.set_critic_learning_rate(1e-3);
  options.config.set_alpha_learning_rate(1e-3);
  options.config.set_eval_episodes(2);
  options.evaluate_eval_sets = false;
  options.seed = 0;
  options.show_progress = false;
  ASSERT_OK_AND_ASSIGN(results::RunResult result, rl::Train(options));
  std::printf("%s", rl::ResultTable(result).c_str());
  const double final_return =
      results::SetAverageReturn(result.evaluations(result.evaluations_size() - 1).sets(0));
  // DI-friction returns are in [0, 100]: steps spent within 0.1 of the goal; random: ~0.1
  EXPECT_GT(final_return, 40.0);
}

}  // namespace
}  // namespace ctxrl
