// Learning test: on reacher_easy with actuator inversion, Concat (told the context) beats DR (SAC
// with no context input) at the same CI-sized budget. Both train on two contexts of the training
// set, its ends (length 0.8 with actuator factor -1, length 1.2 with +1), and are evaluated on all
// 20 training contexts (11 with factor -1, 9 with +1). A memoryless policy that sees no context
// acts the same under both signs, where the same action turns the arm opposite ways.
// Budget (tests/mujoco_learning.h), that of //tests:dr_learns_later_envs_test on two contexts:
// 1 000 random vector steps, then 40 000 training vector steps of one update at batch 256 (128
// per context); actor and critics of two hidden layers of 64 with the reference code's critic and
// temperature learning rates (1e-3); a deterministic evaluation of 10 episodes per context every
// 5 000 steps, scored as the protocol scores a run (the better of its last two evaluations), seed
// 0. The margin: Concat measured 331 against DR's 135, and above DR at every evaluation from
// 20 000 steps on.
// Measurements and why this budget: docs/learning_tests.md
#include <cstdio>

#include "base/status_matchers.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "tests/mujoco_learning.h"

namespace ctxrl::testing {
namespace {

constexpr int kSteps = 40000;
constexpr int kNetworkWidth = 64;
// Concat's score must exceed DR's by this much (measured: 196)
constexpr double kMargin = 100.0;

MujocoBudget BothSigns() {
  MujocoBudget budget;
  budget.num_train_envs = 2;
  budget.batch_per_context = 128;
  budget.total_steps = kSteps;
  budget.network_width = kNetworkWidth;
  budget.reference_learning_rates = true;
  return budget;
}

void PrintScores(const char* method, const results::RunResult& run) {
  std::printf("%s: score %.1f (factor -1: %.1f, +1: %.1f)\n", method, TrainScore(run),
              TrainScoreWhere(run, "action_factor", -1.0),
              TrainScoreWhere(run, "action_factor", 1.0));
}

TEST(ConcatBeatsDrOnReacherTest, TheContextPaysUnderActuatorInversion) {
  ASSERT_OK_AND_ASSIGN(results::RunResult concat,
                       TrainOnMujoco("reacher_easy", "concat", BothSigns()));
  ASSERT_OK_AND_ASSIGN(results::RunResult dr, TrainOnMujoco("reacher_easy", "dr", BothSigns()));
  PrintScores("Concat", concat);
  PrintScores("DR", dr);
  EXPECT_GT(TrainScore(concat), TrainScore(dr) + kMargin);
}

}  // namespace
}  // namespace ctxrl::testing
