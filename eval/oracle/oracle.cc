#include "eval/oracle/oracle.h"

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/status_macros.h"
#include "eval/oracle/double_integrator_oracle.h"
#include "eval/oracle/ode_oracle.h"
#include "rl/trainer.h"

namespace ctxrl::eval::oracle {

std::vector<std::string> OracleEnvNames() { return {"di", "di_friction", "ode"}; }

absl::StatusOr<std::unique_ptr<Controller>> MakeOracleController(const std::string& env,
                                                                 const envs::Context& context) {
  if (env == "di" || env == "di_friction") {
    CTXRL_ASSIGN_OR_RETURN(const DoubleIntegratorModel model,
                           DoubleIntegratorModelFor(env, context));
    return std::make_unique<DoubleIntegratorOracle>(model);
  }
  if (env == "ode") {
    CTXRL_ASSIGN_OR_RETURN(const OdeModel model, OdeModelFor(env, context));
    return std::make_unique<OdeOracle>(model);
  }
  return absl::InvalidArgumentError(absl::StrCat(
      "no oracle for env '", env, "'; envs with one: ", absl::StrJoin(OracleEnvNames(), ", ")));
}

absl::StatusOr<OracleScores> MeasureOracleScores(const std::vector<std::string>& envs,
                                                 const EvaluationProtocol& protocol) {
  OracleScores scores;
  const std::vector<std::string> known = OracleEnvNames();
  for (const std::string& env : envs) {
    if (std::find(known.begin(), known.end(), env) == known.end()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "no oracle for env '", env, "'; envs with one: ", absl::StrJoin(known, ", ")));
    }
    for (envs::ContextSetKind kind : envs::kAllContextSetKinds) {
      CTXRL_ASSIGN_OR_RETURN(const SetReturns set,
                             EvaluateContextSet(env, kind, protocol, MakeOracleController));
      OracleRow* row = scores.add_rows();
      row->set_env(env);
      row->set_set(rl::ResultContextSet(kind));
      row->set_aer(set.aer);
      row->set_controller(set.controller);
      row->set_episodes_per_context(protocol.episodes_per_context);
    }
  }
  return scores;
}

}  // namespace ctxrl::eval::oracle
