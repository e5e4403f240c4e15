// File: envs/ode.h
//
// The contextual ODE of Beukman et al. (2023) in the DMA*-SH variant (DMASH
// `dmash/envs/ode.py`, docs/environments.md), registered as "ode".
//
// A scalar state x is driven by an action read as the complex number a = a0 + i*a1:
//   xdot = Re(c0 * a + c1 * a^2) = c0 * a0 + c1 * (a0^2 - a1^2)
//   x    = clip(x + xdot * dt, -20, 20),   dt = 0.01
// (force magnitude 1: the action is used as is). The reward is read on the new state from
// buckets of |x|: < 0.05 -> 1, < 0.1 -> 1/2, < 0.2 -> 1/3, < 0.5 -> 1/4, < 2 -> 0.05, else 0.
// An episode starts at x ~ U(-1, 1) and never terminates: it is truncated after 200 steps, so a
// return lies in [0, 200].
//
// Observation [x] (1, in [-20, 20]). Action [a0, a1] (2, in [-1, 1]; finite values outside
// are clipped; the reference does not clip).
// Contexts: c0 (default 1) and c1 (default 0), any finite real (the reference env's defaults
// and domain; its names are parameter_0 and parameter_1).
#ifndef CTXRL_ENVS_ODE_H_
#define CTXRL_ENVS_ODE_H_

#include <cstdint>
#include <memory>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "envs/env.h"
#include "envs/episode_clock.h"

namespace ctxrl::envs {

class Ode : public Env {
 public:
  static constexpr double kDt = 0.01;
  static constexpr double kMaxAbsX = 20.0;
  static constexpr int kMaxEpisodeSteps = 200;

  Ode();

  const EnvSpec& spec() const override { return spec_; }
  absl::Status SetContext(const Context& context) override;
  const Context& context() const override { return context_; }
  absl::StatusOr<TimeStep> Reset(uint64_t seed) override;
  absl::StatusOr<TimeStep> Step(absl::Span<const double> action) override;

  // The bucketed reward of a state x (see the file comment).
  static double Reward(double x);

 private:
  TimeStep MakeTimeStep(StepType type, double reward) const;

  EnvSpec spec_;
  Context context_;  // complete; applied at the next Reset

  double c0_ = 1.0;  // of the running episode
  double c1_ = 0.0;
  double x_ = 0.0;
  EpisodeClock clock_{kMaxEpisodeSteps};
};

std::unique_ptr<Env> MakeOde();

}  // namespace ctxrl::envs

#endif  // CTXRL_ENVS_ODE_H_
