// The baseline of the DI learning tests: DR, with the same budget (tests/di_learning.h), does
// not solve DI — it cannot tell the mirrored actuator signs apart. Its score (the better AER of
// the last two evaluations) is the comparison for each method's (measured, seed 0: 0.0 / 0.0 / 0.7,
// train / eval-in / eval-out; it had reached 13.1 at 20 000 steps and lost it by 25 000); the
// assertion is the unaware-policy bound, which only a leak of the context into DR's inputs could
// break.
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
