// File: eval/oracle/controller.h
//
// A controller that is told its context: it is built for one context of one env (the true
// physical parameters, not inferred), and then acts on observations alone. The oracle
// controllers (eval/oracle/oracle.h) and the simple laws they are compared with
// (eval/oracle/alternatives.h) implement it; eval/oracle/evaluation.h plays them under the
// trainer's evaluation protocol.
#ifndef CTXRL_EVAL_ORACLE_CONTROLLER_H_
#define CTXRL_EVAL_ORACLE_CONTROLLER_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "envs/env.h"

namespace ctxrl::eval::oracle {

class Controller {
 public:
  virtual ~Controller() = default;

  // What results and tables call it ("di_reachability_planner").
  virtual std::string name() const = 0;

  // Starts an episode at `observation` (the Reset TimeStep's, [observation_dim]) that will
  // last `episode_steps` steps. InvalidArgument for an observation of the wrong size.
  virtual absl::Status Reset(absl::Span<const double> observation, int episode_steps) = 0;

  // The action [action_dim] for the current `observation`, the TimeStep after the previous
  // action. REQUIRES: Reset was called, and at most `episode_steps` Acts since.
  virtual std::vector<double> Act(absl::Span<const double> observation) = 0;
};

// Builds the controller for `context` (completed, every parameter named) of env `env`.
using ControllerFactory = std::function<absl::StatusOr<std::unique_ptr<Controller>>(
    const std::string& env, const envs::Context& context)>;

}  // namespace ctxrl::eval::oracle

#endif  // CTXRL_EVAL_ORACLE_CONTROLLER_H_
