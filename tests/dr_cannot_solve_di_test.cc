// The baseline of the DI learning tests: DR, with the same budget and CI-sized networks
// (tests/di_learning.h), does not solve DI — it cannot tell the mirrored actuator signs apart.
// Its score (the better AER of the last two evaluations) is the comparison for each method's
// (measured, seed 0: 0.55 / 0.62 / 0.85, train / eval-in / eval-out; with the paper's 256-wide
// networks 0.0 / 0.0 / 0.7); the assertion is the unaware-policy bound, which only a leak of the
// context into DR's inputs could break.
#include "base/status_matchers.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "tests/di_learning.h"

namespace ctxrl::testing {
namespace {

TEST(DrCannotSolveDiTest, StaysBelowTheBoundOfAnyUnawarePolicy) {
  ASSERT_OK_AND_ASSIGN(results::RunResult run, TrainOnDi("dr"));
  EXPECT_LT(Score(run, results::CONTEXT_SET_TRAIN), kBeyondAnyUnawarePolicy);
}

}  // namespace
}  // namespace ctxrl::testing
