// Learning test: SAC (DR) on DI-friction reaches the goal on the paper's 20 training contexts.
// Budget, the paper's reduced to fit CI on a loaded 2-core machine: batch 12 per context (240),
// 2000 random vector steps (paper 5000) and 25 000 training steps (paper 100 000), one update
// each; evaluation of the training contexts at step 0 and at the end, 2 episodes each (paper 10).
// The reference code's learning rates (critic and temperature 1e-3, actor 3e-4), since with
// Table 3's 3e-4 SAC does not find the goal within the budget.
// Measurements and the history of its budget: docs/learning_tests.md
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
  options.schedule.set_num_train_envs(20);
  options.schedule.set_learning_starts(2000);
  options.schedule.set_total_steps(25000);
  options.evaluation.set_every(25000);
  options.sac.set_critic_learning_rate(1e-3);
  options.sac.set_alpha_learning_rate(1e-3);
  options.evaluation.set_episodes(2);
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
