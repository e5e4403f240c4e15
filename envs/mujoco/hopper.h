// File: envs/mujoco/hopper.h
//
// One-legged hopper (Gymnasium `Hopper-v5`, with the gravity and actuator-strength contexts of
// the authors' later release, registered there without termination; docs/environments.md),
// registered as "hopper". walker2d's torso and one of its legs with a longer foot, other joint
// damping and contacts, and its own healthy test. Model: hopper.xml.
//
// Physics: RK4 at 0.002 s, 4 MuJoCo steps per 0.008 s control step, 1000 steps (8 s), never
// terminates (truncated), also when it falls: the reference registers the env with
// terminate_when_unhealthy = false.
//
// Contexts (in this order), applied to the compiled model:
//   gravity            g in m/s^2, default 9.81, domain [0, inf): opt.gravity = (0, 0, -g).
//   actuator_strength  default 1, domain (0, inf): every motor's gear = 200 * strength.
//
// Observation [11]: qpos without rootx [5] (rootz = torso height in m, rooty and the three
//   joint angles in rad), then qvel clipped to [-10, 10] [6].
// Action [3]: motor controls (thigh, leg, foot) in [-1, 1]; torque = 200 * strength * ctrl N m.
// Reward: forward + healthy - control with forward = (x after - x before) / 0.008 (rootx in m,
//   so the torso's mean forward speed over the step in m/s), healthy = 1 while IsHealthy, else
//   0, control = 1e-3 * sum(ctrl^2) of the clipped action. Unbounded.
// Initial state: qpos = qpos0 + U(-0.005, 0.005) per coordinate (qpos0 = 0 but rootz = 1.25),
//   then qvel = U(-0.005, 0.005) per coordinate, drawn in that order.
#ifndef CTXRL_ENVS_MUJOCO_HOPPER_H_
#define CTXRL_ENVS_MUJOCO_HOPPER_H_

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

class HopperEnv : public MujocoEnv {
 public:
  static constexpr char kRunfile[] = "ctxrl/envs/mujoco/hopper.xml";
  static constexpr double kControlTimestep = 0.008;  // s: 4 x 0.002
  static constexpr int kMaxEpisodeSteps = 1000;
  static constexpr double kResetNoise = 5e-3;
  static constexpr double kControlCostWeight = 1e-3;
  static constexpr double kHealthyReward = 1.0;
  static constexpr double kVelocityClip = 10.0;  // observed |qvel| at most this

  // The env on the MJCF document `xml` (hopper.xml's text or a test variant), default context.
  // InvalidArgument with MuJoCo's message if it does not compile, or if it lacks 6 single-dof
  // joints (rootx, rootz, rooty first) or 3 actuators.
  static absl::StatusOr<std::unique_ptr<HopperEnv>> Create(const std::string& xml);

  // The compiled model for a complete, validated context (spec order).
  absl::StatusOr<MjModelPtr> BuildModel(const Context& context) const override;

  // Gymnasium's healthy test of the state `qpos` [6] and `qvel` [6] (unclipped): every element
  // of the state after rootx and rootz (qpos[2..5], then all of qvel, the forward speed
  // included) in (-100, 100), the torso height qpos[1] > 0.7 m and its angle qpos[2] in
  // (-0.2, 0.2) rad, all strict. REQUIRES: qpos.size() == qvel.size() == 6.
  static bool IsHealthy(absl::Span<const double> qpos, absl::Span<const double> qvel);

 protected:
  absl::Status InitializeEpisode(const mjModel& model, const Context& context, Rng& rng,
                                 mjData& data) const override;
  // Also records rootx before the step, for the forward reward.
  void BeforeStep(absl::Span<const double> action, mjData& data) const override;
  void Observe(const mjModel& model, const mjData& data, absl::Span<double> out) const override;
  double Reward(const mjModel& model, const mjData& data) const override;

 private:
  explicit HopperEnv(MjModelPtr base);

  MjModelPtr base_;  // compiled hopper.xml, default context
  // rootx before the running step: written by BeforeStep, read by Reward of the same Step
  mutable double x_before_ = 0.0;
};

// The registered "hopper": hopper.xml from the runfiles, default context. NotFound if the MJCF
// is not in the runfiles; InvalidArgument if it does not compile.
absl::StatusOr<std::unique_ptr<Env>> MakeHopper();

}  // namespace ctxrl::envs::mujoco

#endif  // CTXRL_ENVS_MUJOCO_HOPPER_H_
