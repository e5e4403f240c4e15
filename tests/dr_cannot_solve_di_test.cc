// The baseline of the DI learning tests: DR, with the same budget and CI-sized networks
// (tests/di_learning.h), does not solve DI — it cannot tell the mirrored actuator signs apart.
// Its score (the better AER of the last two evaluations) is the one each method's test beats; the
// assertion is the bound of any context-unaware policy, which only a leak of the context into
// DR's inputs could break.
// Measurements and the history of its budget: docs/learning_tests.md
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
