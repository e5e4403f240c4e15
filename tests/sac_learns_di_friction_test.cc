// Learning test: SAC (DR) on DI-friction reaches the goal on the paper's 20 training contexts,
// in most of seeds 0, 1, 2. DI-friction's contexts change the friction, not the actuator's sign,
// so a policy that sees no context can solve them all (paper §5.3).
// Budget: the learning tests' DI budget (tests/di_learning.h: the reference code's learning
// rates, 64-wide networks, 2 000 random and 30 000 training vector steps, batch 12 per context)
// on DI-friction. A seed finds the sparse goal abruptly, somewhere between 20 000 and 35 000
// steps at this size, hence a majority of seeds rather than one.
// Measurements and the history of its budget: docs/learning_tests.md
#include <vector>

#include "base/status_matchers.h"
#include "gtest/gtest.h"
#include "tests/di_learning.h"

namespace ctxrl::testing {
namespace {

// DI-friction returns are in [0, 100], the steps spent within 0.1 of the goal; random actions
// score about 0.1
constexpr double kReachesTheGoal = 40.0;

TEST(SacLearnsDiFrictionTest, ReachesTheGoalOnTrainingContextsWithinTheBudget) {
  DiBudget budget;
  budget.env = "di_friction";
  ASSERT_OK_AND_ASSIGN(std::vector<double> aers,
                       TrainSeedsUntilMajority("dr", "", kLearningSeeds, kReachesTheGoal, budget));
  EXPECT_GT(CountAbove(aers, kReachesTheGoal), kLearningSeeds / 2)
      << "training-set AER by seed: " << AersBySeed(aers);
}

}  // namespace
}  // namespace ctxrl::testing
