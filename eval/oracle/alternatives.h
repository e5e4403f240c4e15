// File: eval/oracle/alternatives.h
//
// Simpler controllers the oracles are compared with (docs/oracle.md), each also told the
// context, and a local search that tries to improve on a controller's episode. They exist to
// check that the oracle's return is the best one found, not to be used for anything else.
#ifndef CTXRL_EVAL_ORACLE_ALTERNATIVES_H_
#define CTXRL_EVAL_ORACLE_ALTERNATIVES_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "envs/env.h"
#include "eval/oracle/controller.h"
#include "eval/oracle/double_integrator_oracle.h"
#include "eval/oracle/ode_oracle.h"

namespace ctxrl::eval::oracle {

// Always acts 0 ("zero"). Any env with `action_dim` actions.
class ZeroController : public Controller {
 public:
  explicit ZeroController(int action_dim) : action_dim_(action_dim) {}
  std::string name() const override { return "zero"; }
  absl::Status Reset(absl::Span<const double> observation, int episode_steps) override;
  std::vector<double> Act(absl::Span<const double> observation) override;

 private:
  int action_dim_;
};

// DI / DI-friction: per axis the force clamp(mass (-kp p - kd v), -1, 1) (an acceleration law
// with the mass and action factor undone), "di_pd(kp, kd)".
class DoubleIntegratorPdController : public Controller {
 public:
  // REQUIRES: kp, kd finite.
  DoubleIntegratorPdController(const DoubleIntegratorModel& model, double kp, double kd);
  std::string name() const override;
  absl::Status Reset(absl::Span<const double> observation, int episode_steps) override;
  std::vector<double> Act(absl::Span<const double> observation) override;

 private:
  DoubleIntegratorModel model_;
  double kp_, kd_;
};

// DI / DI-friction: per axis, the fastest approach to the origin that can still stop on it:
// of the next velocities the force can reach, the one with the most speed towards the origin
// whose full-braking stopping distance (simulated on the exact model) does not carry the axis
// past the origin. A discrete bang-bang rest-to-rest law aimed at the centre of the goal,
// "di_bang_bang_to_origin".
class DoubleIntegratorBangBangController : public Controller {
 public:
  explicit DoubleIntegratorBangBangController(const DoubleIntegratorModel& model) : model_(model) {}
  std::string name() const override { return "di_bang_bang_to_origin"; }
  absl::Status Reset(absl::Span<const double> observation, int episode_steps) override;
  std::vector<double> Act(absl::Span<const double> observation) override;

 private:
  DoubleIntegratorModel model_;
};

// ODE: a = (clamp(-gain x / c0, -1, 1), 0), a proportional law that knows c0 but ignores c1
// (zero action when c0 = 0), "ode_proportional_c0(gain)". With gain = 1 / dt it asks for the
// rate that lands on 0 as if c1 were 0.
class OdeProportionalController : public Controller {
 public:
  OdeProportionalController(const OdeModel& model, double gain) : model_(model), gain_(gain) {}
  std::string name() const override;
  absl::Status Reset(absl::Span<const double> observation, int episode_steps) override;
  std::vector<double> Act(absl::Span<const double> observation) override;

 private:
  OdeModel model_;
  double gain_;
};

struct LocalSearchOptions {
  int population = 200;  // open-loop sequences tried per iteration
  int iterations = 40;
  double initial_stddev = 0.1;  // of the Gaussian perturbation of each action element
  double min_stddev = 0.02;
  int elites = 10;  // best sequences the next mean and spread are fitted to
  uint64_t seed = 0;
};

// An elitist cross-entropy search over open-loop action sequences in a DI / DI-friction `env`
// (its current context), every episode started by Reset(reset_seed), starting from `actions`
// [steps, action_dim] (e.g. those a controller took): each iteration perturbs the mean, keeps
// the best sequence found so far among the elites, and refits the mean and spread to them.
// Returns the best return found, which is at least that of `actions`. Sequences are ranked by
// return, ties broken by the summed distance of p outside the goal (1e-3 per metre: less than
// one reward in total), which draws the search towards the goal. Errors: the env's, and
// InvalidArgument for an empty `actions` or an env whose observation has fewer than 2 entries.
absl::StatusOr<double> LocalSearchReturn(envs::Env& env, uint64_t reset_seed,
                                         const std::vector<std::vector<double>>& actions,
                                         const LocalSearchOptions& options = {});

}  // namespace ctxrl::eval::oracle

#endif  // CTXRL_EVAL_ORACLE_ALTERNATIVES_H_
