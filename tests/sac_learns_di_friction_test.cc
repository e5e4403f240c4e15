// Learning test: SAC (DR) on DI-friction, training on contexts of the paper's training set.
//
// Schedule, reduced from the paper's to fit CI on a loaded 2-core machine: NUM_ENVS training
// contexts evenly spaced over the 20 of the training set, RANDOM random vector steps, STEPS
// training steps (one update each, 12 transitions per context per batch), deterministic
// evaluation of the training contexts at the end (2 episodes each).
#include <string>

#include "base/status_matchers.h"
#include "eval/results.pb.h"
#include "gtest/gtest.h"
#include "rl/trainer.h"

namespace ctxrl {
namespace {

TEST(SacLearnsDiFrictionTest, ReachesTheGoalOnTrainingContextsWithinTheBudget) {
  rl::TrainerOptions options;
  options.env = "di_friction";
  options.config.set_num_train_envs(20);
  options.config.set_learning_starts(2000);
  options.config.set_total_steps(30000);
  options.config.set_eval_every(10000);
  options.config.set_eval_episodes(2);
  options.evaluate_eval_sets = false;
  options.seed = 0;
  options.show_progress = false;
  ASSERT_OK_AND_ASSIGN(eval::RunResult result, rl::Train(options));
  std::printf("%s", rl::ResultTable(result).c_str());
  const double final_return =
      rl::SetAverageReturn(result.evaluations(result.evaluations_size() - 1).sets(0));
  EXPECT_GT(final_return, 20.0);
}

}  // namespace
}  // namespace ctxrl
