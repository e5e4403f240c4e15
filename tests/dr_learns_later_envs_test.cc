// Learning test: SAC (DR, no context input) learns the later release's five MuJoCo envs,
// reacher_easy, reacher_hard, cheetah_run, hopper and walker2d, each under one fixed context (the default: length 1 and
// actuator factor +1; gravity 9.81 and actuator strength 1), well beyond what uniformly random
// actions score there.
// Budget (tests/mujoco_learning.h), the reference's schedule reduced to fit CI: one env, 1 000
// random steps, then 40 000 training steps of one update at batch 256; actor and critics of two
// hidden layers of 64 (Table 3: 256) with the reference code's critic and temperature learning
// rates (1e-3; the actor's 3e-4); a deterministic evaluation of 10 episodes every 5 000 steps,
// scored as the protocol scores a run (the better of its last two evaluations), seed 0.
// Measurements, the random policy's scores and why this budget: docs/learning_tests.md
#include <cstdio>
#include <string>
#include <vector>

#include "base/status_matchers.h"
#include "envs/env.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "tests/mujoco_learning.h"

namespace ctxrl::testing {
namespace {

constexpr int kSteps = 40000;
constexpr int kNetworkWidth = 64;
constexpr int kRandomEpisodes = 10;

// Trains DR on `env` under `context`; expects its score above `required`, which itself lies far
// above the random policy's AER (checked too, so that the bound keeps its meaning).
void ExpectDrLearns(const std::string& env, const envs::Context& context, double required) {
  MujocoBudget budget;
  budget.train_contexts = {context};
  budget.total_steps = kSteps;
  budget.network_width = kNetworkWidth;
  budget.reference_learning_rates = true;
  ASSERT_OK_AND_ASSIGN(const double random,
                       RandomPolicyAer(env, budget.train_contexts, kRandomEpisodes));
  ASSERT_OK_AND_ASSIGN(results::RunResult run, TrainOnMujoco(env, "dr", budget));
  const double score = TrainScore(run);
  std::printf("%s: random actions %.1f, untrained %.1f, score %.1f (required %.1f)\n",
              env.c_str(), random, InitialTrainAer(run), score, required);
  EXPECT_LT(random, required / 4) << "the bound no longer means 'well above random'";
  EXPECT_GT(score, required) << "random actions " << random;
}

// random actions 23, the untrained policy 35: it scores only when a target starts within reach
TEST(DrLearnsLaterEnvsTest, ReachesTheReacherEasyTargetWithinTheBudget) {
  ExpectDrLearns("reacher_easy", envs::Context{{{"length", 1.0}, {"action_factor", 1.0}}},
                 250.0);
}

// random actions 5, the untrained policy 0: the finger must come within 0.025 m of the target
// centre (reacher_easy: 0.06), so returns stay a lottery for longer; seeds 0 / 1 at 30 000,
// 35 000, 40 000 steps: 97.1 / 290.5 / 199.2 and 0.7 / 0.0 / 191.9
TEST(DrLearnsLaterEnvsTest, ReachesTheReacherHardTargetWithinTheBudget) {
  ExpectDrLearns("reacher_hard", envs::Context{{{"length", 1.0}, {"action_factor", 1.0}}},
                 100.0);
}

// random actions 3, the untrained policy 0.3
TEST(DrLearnsLaterEnvsTest, RunsTheCheetahWithinTheBudget) {
  ExpectDrLearns("cheetah_run", envs::Context{{{"length", 1.0}, {"action_factor", 1.0}}}, 40.0);
}

// random actions -65 here (10 episodes; another 10 gave +26), the untrained policy -74
TEST(DrLearnsLaterEnvsTest, HopsForwardWithinTheBudget) {
  ExpectDrLearns("hopper", envs::Context{{{"gravity", 9.81}, {"actuator_strength", 1.0}}},
                 300.0);
}

// random actions 52 (//envs:rollout), the untrained policy about -27 to 88; at this budget the
// curve is noisy (seeds 0 / 1 at 30 000, 35 000, 40 000 steps: 416 / 391 / 443 and 585 / 451 /
// 483), and the protocol's better-of-the-last-two score keeps it well above the bound
TEST(DrLearnsLaterEnvsTest, WalksWithinTheBudget) {
  ExpectDrLearns("walker2d", envs::Context{{{"gravity", 9.81}, {"actuator_strength", 1.0}}},
                 250.0);
}

}  // namespace
}  // namespace ctxrl::testing
