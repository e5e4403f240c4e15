// File: eval/oracle/oracle.h
//
// The oracle ceiling of DI, DI-friction and ODE (docs/oracle.md): for each context set, the
// best AER a controller reaches when it is told the context (the true physical parameters)
// instead of inferring it, measured on the episodes a learner is evaluated on. A learner's AER
// on a set cannot usefully be compared with 100 (or 200): even an agent that knows everything
// needs steps to reach the goal, and how many depends on the context and the start.
//
// The oracles, one per env:
//   di, di_friction  DoubleIntegratorOracle (eval/oracle/double_integrator_oracle.h): an exact
//                    reachability planner that enters the goal as early as it can and stays.
//   ode              OdeOracle (eval/oracle/ode_oracle.h): the greedy rate towards 0, optimal.
// The evaluation protocol (start states of the trainer's evaluation episodes) is
// eval/oracle/evaluation.h; the scores file is eval/oracle/oracle.proto, read and written by
// eval/oracle/oracle_scores.h.
//
//   CTXRL_ASSIGN_OR_RETURN(OracleScores scores,
//                          MeasureOracleScores({"di", "di_friction", "ode"}, protocol));
#ifndef CTXRL_EVAL_ORACLE_ORACLE_H_
#define CTXRL_EVAL_ORACLE_ORACLE_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "envs/env.h"
#include "eval/oracle/controller.h"
#include "eval/oracle/evaluation.h"
#include "eval/oracle/oracle.pb.h"

namespace ctxrl::eval::oracle {

// "di", "di_friction", "ode": the envs that have an oracle.
std::vector<std::string> OracleEnvNames();

// The oracle controller of `context` in `env`. InvalidArgument for an env without an oracle
// (naming the ones with) or a context the oracle's model rejects.
absl::StatusOr<std::unique_ptr<Controller>> MakeOracleController(const std::string& env,
                                                                 const envs::Context& context);

// One row per env of `envs` and context set (train, eval_in, eval_out, in that order): the
// oracle's AER under `protocol`. Errors: MakeOracleController's, EvaluateContextSet's.
absl::StatusOr<OracleScores> MeasureOracleScores(const std::vector<std::string>& envs,
                                                 const EvaluationProtocol& protocol);

}  // namespace ctxrl::eval::oracle

#endif  // CTXRL_EVAL_ORACLE_ORACLE_H_
