// File: envs/mujoco/walker2d.h
//
// Planar biped (Gymnasium `Walker2d-v5`, with the gravity and actuator-strength contexts of the
// authors' later release, registered there without termination; docs/environments.md),
// registered as "walker2d". Not the paper's "walker" (dm_control's walker.walk, walker.h): a
// different model, observation and reward. Model: walker2d.xml.
//
// Physics: RK4 at 0.002 s, 4 MuJoCo steps per 0.008 s control step, 1000 steps (8 s), never
// terminates (truncated), also when it falls: the reference registers the env with
// terminate_when_unhealthy = false.
//
// Contexts (in this order), applied to the compiled model:
//   gravity            g in m/s^2, default 9.81, domain [0, inf): opt.gravity = (0, 0, -g).
//   actuator_strength  default 1, domain (0, inf): every motor's gear = 100 * strength.
//
// Observation [17]: qpos without rootx [8] (rootz = torso height in m, rooty and the six joint
//   angles in rad), then qvel clipped to [-10, 10] [9].
// Action [6]: motor controls (thigh, leg, foot, thigh_left, leg_left, foot_left) in [-1, 1];
//   torque = 100 * strength * ctrl N m.
// Reward: forward + healthy - control with forward = (x after - x before) / 0.008 (rootx in m,
//   so the torso's mean forward speed over the step in m/s), healthy = 1 while
//   0.8 < rootz < 2 and -1 < rooty < 1 (strict), else 0, control = 1e-3 * sum(ctrl^2) of the
//   clipped action. Unbounded (a return can be negative or above 1000).
// Initial state: qpos = qpos0 + U(-0.005, 0.005) per coordinate (qpos0 = 0 but rootz = 1.25),
//   then qvel = U(-0.005, 0.005) per coordinate, drawn in that order.
#ifndef CTXRL_ENVS_MUJOCO_WALKER2D_H_
#define CTXRL_ENVS_MUJOCO_WALKER2D_H_

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "base/rng.h"
#include "envs/env.h"
#include "envs/mujoco/model.h"
#include "envs/mujoco/mujoco_env.h"

namespace ctxrl::envs::mujoco {

class Walker2dEnv : public MujocoEnv {
 public:
  static constexpr char kRunfile[] = "ctxrl/envs/mujoco/walker2d.xml";
  static constexpr double kControlTimestep = 0.008;  // s: 4 x 0.002
  static constexpr int kMaxEpisodeSteps = 1000;
  static constexpr double kResetNoise = 5e-3;
  static constexpr double kControlCostWeight = 1e-3;
  static constexpr double kHealthyReward = 1.0;
  static constexpr double kVelocityClip = 10.0;  // observed |qvel| at most this

  // The env on the MJCF document `xml` (walker2d.xml's text or a test variant), default context.
  // InvalidArgument with MuJoCo's message if it does not compile, or if it lacks 9 single-dof
  // joints (rootx, rootz, rooty first) or 6 actuators.
  static absl::StatusOr<std::unique_ptr<Walker2dEnv>> Create(const std::string& xml);

  // The compiled model for a complete, validated context (spec order).
  absl::StatusOr<MjModelPtr> BuildModel(const Context& context) const override;

  // Whether a state with torso height `z` (rootz, m) and angle `angle` (rooty, rad) is healthy:
  // 0.8 < z < 2 and -1 < angle < 1.
  static bool IsHealthy(double z, double angle);

 protected:
  absl::Status InitializeEpisode(const mjModel& model, const Context& context, Rng& rng,
                                 mjData& data) const override;
  // Also records rootx before the step, for the forward reward.
  void BeforeStep(absl::Span<const double> action, mjData& data) const override;
  void Observe(const mjModel& model, const mjData& data, absl::Span<double> out) const override;
  double Reward(const mjModel& model, const mjData& data) const override;

 private:
  explicit Walker2dEnv(MjModelPtr base);

  MjModelPtr base_;  // compiled walker2d.xml, default context
  // rootx before the running step: written by BeforeStep, read by Reward of the same Step
  mutable double x_before_ = 0.0;
};

// The registered "walker2d": walker2d.xml from the runfiles, default context. NotFound if the
// MJCF is not in the runfiles; InvalidArgument if it does not compile.
absl::StatusOr<std::unique_ptr<Env>> MakeWalker2d();

}  // namespace ctxrl::envs::mujoco

#endif  // CTXRL_ENVS_MUJOCO_WALKER2D_H_
