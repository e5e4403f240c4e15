// Learning test: SAC (DR, i.e. no context input) learns cartpole balance under one fixed
// context (the default pole, length 0.5, actuator factor +1) within a bounded budget.
//
// Schedule, reduced from the paper's (20 contexts, 5000 random vector steps, 100 000 steps)
// to fit CI on a loaded 2-core machine: one env, 1000 random steps, then 20 000 training steps
// with one update each at batch 256 (batch_per_context 256 for the single context), two
// deterministic evaluation episodes at step 0 and at the end. Everything else is the paper's
// default (Table 3 learning rates 3e-4, 2 x 256 networks, autotuned alpha, tau 0.005); the
// reference's critic rate 1e-3 did no better here (581 at 10 000 steps vs 686 with 3e-4).
//
// Measured (seed 0, the CPU-independent build of docs/architecture.md): 731 at 20 000 steps,
// 74 s under `bazel test`. At 15 000 steps it scored 649, then 501 after one rounding change (in
// Adam's square root): a single seed there was too close to the bound, so the budget grew.
// (Earlier builds: 776 at 15 000 steps; an -O2 build 671, and 686 / 614 / 718 at 10 000 /
// 12 500 / 15 000 with 1 episode.)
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

constexpr int64_t kSteps = 20000;
// The untrained policy scores ~220 here; balancing most of the 1000 steps scores > 550.
constexpr double kRequiredReturn = 550.0;

TEST(SacLearnsCartpoleTest, BalancesTheDefaultPoleWithinTheBudget) {
  rl::TrainerOptions options;
  options.env = "cartpole";
  envs::Context context;
  context.values = {{"length", 0.5}, {"action_factor", 1.0}};
  options.train_contexts = {context};
  options.evaluate_eval_sets = false;
  options.config.set_batch_per_context(256);
  options.config.set_learning_starts(1000);
  options.config.set_total_steps(kSteps);
  options.config.set_eval_every(kSteps);
  options.config.set_eval_episodes(2);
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
