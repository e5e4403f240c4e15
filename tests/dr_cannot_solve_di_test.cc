// The baseline of the DI learning tests: DR, with the same budgets (tests/di_learning.h), does
// not solve DI — it cannot tell the mirrored actuator signs apart. Its AER is reported for
// comparison with each method's; the assertion is the unaware-policy bound, which must hold.
#include "base/status_matchers.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "tests/di_learning.h"

namespace ctxrl::testing {
namespace {

TEST(DrCannotSolveDiTest, StaysBelowTheBoundOfAnyUnawarePolicyOnTheSmallTask) {
  ASSERT_OK_AND_ASSIGN(results::RunResult run, TrainOnDi("dr", DiTask::kFourContexts));
  EXPECT_LT(FinalAer(run, results::CONTEXT_SET_TRAIN), kBeyondAnyUnawarePolicy);
}

}  // namespace
}  // namespace ctxrl::testing
