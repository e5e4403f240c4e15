// File: envs/double_integrator.h
//
// The 2-D double integrator of the DMA*-SH paper (DMASH `dmash/envs/double_integrator.py`,
// docs/environments.md), registered as "di" (frictionless; contexts mass and
// action_factor = ±1) and "di_friction" (friction; contexts mass and friction).
//
// A point mass in the square [-1, 1]^2 is pushed by a force and must reach the origin. With
// dt = 0.1 s, per step (position first, with the old velocity):
//   force = clip(action * action_factor, -1, 1)            (the clip is after the sign flip)
//   p    += v * dt
//   v     = v * (1 - dt * friction / mass) + force / mass * dt
//   p     = clip(p, -1, 1),  v = clip(v, -1, 1)
//   reward = 1 if ||p||_2 <= 0.1 else 0                     (sparse, on the new state)
// An episode starts at rest in a random corner (|px| > 0.8 and |py| > 0.8, drawn by rejection
// from U(-1, 1)^2) and never terminates: it is truncated after 100 steps, so a return lies in
// [0, 100].
//
// Observation [px, py, vx, vy] (4; positions in m, velocities in m/s, each in [-1, 1]).
// Action [Fx, Fy] (2; N, in [-1, 1]; finite values outside are clipped).
//
// Difference from the reference: the reference keeps the state in float32; we use double.
#ifndef CTXRL_ENVS_DOUBLE_INTEGRATOR_H_
#define CTXRL_ENVS_DOUBLE_INTEGRATOR_H_

#include <array>
#include <cstdint>
#include <memory>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "envs/env.h"
#include "envs/episode_clock.h"

namespace ctxrl::envs {

class DoubleIntegrator : public Env {
 public:
  enum class Variant {
    kFrictionless,  // "di": friction 0; contexts mass (default 1), action_factor (±1, default 1)
    kFriction,      // "di_friction": action_factor 1; contexts mass, friction (defaults 1)
  };

  static constexpr double kDt = 0.1;             // s per step
  static constexpr double kGoalThreshold = 0.1;  // m, reward radius around the origin
  static constexpr double kCornerThreshold = 0.8;
  static constexpr int kMaxEpisodeSteps = 100;

  explicit DoubleIntegrator(Variant variant);

  const EnvSpec& spec() const override { return spec_; }
  absl::Status SetContext(const Context& context) override;
  const Context& context() const override { return context_; }
  absl::StatusOr<TimeStep> Reset(uint64_t seed) override;
  absl::StatusOr<TimeStep> Step(absl::Span<const double> action) override;

 private:
  TimeStep MakeTimeStep(StepType type, double reward) const;

  Variant variant_;
  EnvSpec spec_;
  Context context_;  // complete; applied at the next Reset

  // the physics of the running episode (the context at its Reset)
  double mass_ = 1.0;
  double friction_ = 0.0;
  double action_factor_ = 1.0;

  std::array<double, 2> position_ = {0.0, 0.0};
  std::array<double, 2> velocity_ = {0.0, 0.0};
  EpisodeClock clock_{kMaxEpisodeSteps};
};

// The registered instances: "di" and "di_friction" under their default contexts.
std::unique_ptr<Env> MakeDoubleIntegrator();
std::unique_ptr<Env> MakeDoubleIntegratorFriction();

}  // namespace ctxrl::envs

#endif  // CTXRL_ENVS_DOUBLE_INTEGRATOR_H_
