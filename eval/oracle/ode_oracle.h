// File: eval/oracle/ode_oracle.h
//
// The oracle of the contextual ODE (envs/ode.h), told c0 and c1:
//   x' = clip(x + dt xdot, -20, 20),   xdot = c0 a0 + c1 (a0^2 - a1^2),   a in [-1, 1]^2,
// rewarded by buckets of |x'| (< 0.05 -> 1, < 0.1 -> 1/2, < 0.2 -> 1/3, < 0.5 -> 1/4, < 2 ->
// 0.05). Over the square of actions xdot is continuous on a connected set, so it covers the
// whole interval [lo, hi] between its minimum and maximum, and 0 (a = 0) lies in it: the
// system is the single integrator x' = x + dt u with u in [lo, hi] ∋ 0.
//
// The controller is greedy: it asks for u = clamp(-x / dt, lo, hi), i.e. it moves towards 0 as
// fast as the context allows and lands on 0 (to rounding) when it can, then holds it with
// u = 0. This is optimal, not just good: the states reachable after t steps form an interval
// (the previous one widened by dt [lo, hi]), the greedy state is that interval's point nearest
// 0 at every t at once, and the reward is a non-increasing function of |x|, so no controller
// earns more at any step. The action that gives u is found on the segment from a = 0 to the
// action that maximises (or minimises) xdot, by bisection on that segment (xdot is 0 at one
// end and the extreme at the other, so some point in between gives u).
#ifndef CTXRL_EVAL_ORACLE_ODE_ORACLE_H_
#define CTXRL_EVAL_ORACLE_ODE_ORACLE_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "envs/env.h"
#include "eval/oracle/controller.h"

namespace ctxrl::eval::oracle {

// The known physics of one ODE context.
struct OdeModel {
  double c0 = 1.0;
  double c1 = 0.0;

  // xdot for action [a0, a1], as envs::Ode computes it.
  double Rate(double a0, double a1) const;
  // The smallest and largest xdot over a in [-1, 1]^2 (lo <= 0 <= hi).
  double MinRate() const;
  double MaxRate() const;
  // An action [a0, a1] in [-1, 1]^2 whose Rate is `rate` (to rounding).
  // REQUIRES: MinRate() <= rate <= MaxRate().
  std::vector<double> ActionFor(double rate) const;
};

// The model of `context` in env "ode". InvalidArgument for another env or a context the env
// rejects (envs::CompleteContext's message).
absl::StatusOr<OdeModel> OdeModelFor(const std::string& env, const envs::Context& context);

class OdeOracle : public Controller {
 public:
  explicit OdeOracle(const OdeModel& model) : model_(model) {}

  // "ode_greedy_exact".
  std::string name() const override;
  // InvalidArgument for an observation of size != 1 or episode_steps < 1.
  absl::Status Reset(absl::Span<const double> observation, int episode_steps) override;
  std::vector<double> Act(absl::Span<const double> observation) override;

 private:
  OdeModel model_;
};

}  // namespace ctxrl::eval::oracle

#endif  // CTXRL_EVAL_ORACLE_ODE_ORACLE_H_
