// The baseline of the DI learning tests: DR, with the same budget (tests/di_learning.h), does
// not solve DI — it cannot tell the mirrored actuator signs apart. Its score (the better AER of
// the last two evaluations) is the comparison for each method's (measured, seed 0, final
// evaluation: 0.0 / 0.1 / 0.0; it had reached 19 at 25 000 steps); the assertion is the
// unaware-policy bound, which only a leak of the context into DR's inputs could break.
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
