#include "eval/oracle/oracle.h"

#include <memory>
#include <string>

#include "base/status_matchers.h"
#include "envs/context_sets.h"
#include "eval/oracle/evaluation.h"
#include "eval/oracle/oracle.pb.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"

namespace ctxrl::eval::oracle {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::HasSubstr;

TEST(OracleTest, EachEnvGetsItsOracle) {
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Controller> di,
                       MakeOracleController("di", {{{"mass", 1.0}, {"action_factor", -1.0}}}));
  EXPECT_EQ(di->name(), "di_reachability_planner");
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Controller> friction,
                       MakeOracleController("di_friction", {}));
  EXPECT_EQ(friction->name(), "di_reachability_planner");
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Controller> ode, MakeOracleController("ode", {}));
  EXPECT_EQ(ode->name(), "ode_greedy_exact");
  EXPECT_THAT(
      MakeOracleController("cartpole", {}).status(),
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr("no oracle for env 'cartpole'; envs with one: di, di_friction, ode")));
  EXPECT_THAT(MakeOracleController("di", {{{"friction", 1.0}}}).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("friction")));
}

TEST(OracleTest, ScoresHaveOneRowPerEnvAndSetInOrder) {
  EvaluationProtocol protocol;
  protocol.episodes_per_context = 2;
  ASSERT_OK_AND_ASSIGN(const OracleScores scores, MeasureOracleScores({"ode", "di"}, protocol));
  ASSERT_EQ(scores.rows_size(), 6);
  const results::ContextSet sets[] = {results::CONTEXT_SET_TRAIN, results::CONTEXT_SET_EVAL_IN,
                                      results::CONTEXT_SET_EVAL_OUT};
  for (int i = 0; i < 6; ++i) {
    const OracleRow& row = scores.rows(i);
    EXPECT_EQ(row.env(), i < 3 ? "ode" : "di");
    EXPECT_EQ(row.set(), sets[i % 3]);
    EXPECT_EQ(row.episodes_per_context(), 2);
    EXPECT_EQ(row.controller(), i < 3 ? "ode_greedy_exact" : "di_reachability_planner");
  }
  // the rows are the evaluator's AERs
  ASSERT_OK_AND_ASSIGN(
      const SetReturns eval_in,
      EvaluateContextSet("ode", envs::ContextSetKind::kEvalIn, protocol, MakeOracleController));
  EXPECT_EQ(scores.rows(1).aer(), eval_in.aer);
  // DI: the goal in under 25 steps from any corner for every training mass; ODE: the best
  // bucket within ~20 steps for most contexts
  EXPECT_GT(scores.rows(3).aer(), 80.0);
  EXPECT_LT(scores.rows(3).aer(), 92.0);
  EXPECT_GT(scores.rows(0).aer(), 150.0);
  EXPECT_THAT(MeasureOracleScores({"ode", "walker"}, protocol).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("'walker'")));
}

}  // namespace
}  // namespace ctxrl::eval::oracle
