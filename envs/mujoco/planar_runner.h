// File: envs/mujoco/planar_runner.h
//
// Gymnasium's planar runners (`Hopper-v5`, `Walker2d-v5`) with the gravity and actuator-strength
// contexts of the authors' later release, registered there without termination
// (docs/environments.md). One class for all of them: a runner is a torso on the root joints
// rootx, rootz, rooty followed by `num_hinges` hinges with one motor each; what tells hopper and
// walker2d apart is their MJCF and their healthy test (PlanarRunnerBody). hopper.h and
// walker2d.h document each env and register it.
//
// Physics: the MJCF's RK4 at 0.002 s, 4 MuJoCo steps per 0.008 s control step, 1000 steps (8 s),
// never terminates (truncated), also when it falls: the reference registers the envs with
// terminate_when_unhealthy = false.
//
// Contexts (in this order), applied to the compiled model:
//   gravity            g in m/s^2, default 9.81, domain [0, inf): opt.gravity = (0, 0, -g).
//   actuator_strength  default 1, domain (0, inf): every motor's gear = the MJCF's * strength.
//
// Observation [2 num_hinges + 5]: qpos without rootx [num_hinges + 2] (rootz = torso height in m,
//   rooty and the joint angles in rad), then qvel clipped to [-10, 10] [num_hinges + 3].
// Action [num_hinges]: motor controls in [-1, 1]; torque = gear * strength * ctrl N m.
// Reward: forward + healthy - control with forward = (x after - x before) / 0.008 (rootx in m, so
//   the torso's mean forward speed over the step in m/s), healthy = 1 while the body's healthy
//   test passes, else 0, control = 1e-3 * sum(ctrl^2) of the clipped action. Unbounded.
// Initial state: qpos = qpos0 + U(-0.005, 0.005) per coordinate, then qvel = U(-0.005, 0.005)
//   per coordinate, drawn in that order (Gymnasium's reset_model).
#ifndef CTXRL_ENVS_MUJOCO_PLANAR_RUNNER_H_
#define CTXRL_ENVS_MUJOCO_PLANAR_RUNNER_H_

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

// What one planar runner adds to the shared dynamics above.
struct PlanarRunnerBody {
  std::string name;     // the registered env name (EnvSpec::name, error messages)
  int num_hinges = 0;   // joints after rootx, rootz, rooty; one motor each
  // Gymnasium's healthy test of the state `qpos` and `qvel` [num_hinges + 3] each (unclipped).
  bool (*is_healthy)(absl::Span<const double> qpos, absl::Span<const double> qvel) = nullptr;
};

class PlanarRunnerEnv : public MujocoEnv {
 public:
  static constexpr double kControlTimestep = 0.008;  // s: 4 x 0.002
  static constexpr int kMaxEpisodeSteps = 1000;
  static constexpr double kResetNoise = 5e-3;
  static constexpr double kControlCostWeight = 1e-3;
  static constexpr double kHealthyReward = 1.0;
  static constexpr double kVelocityClip = 10.0;  // observed |qvel| at most this

  // The env of `body` on the MJCF document `xml`, default context. InvalidArgument with MuJoCo's
  // message if it does not compile, or if it lacks body.num_hinges + 3 single-dof joints (rootx,
  // rootz and rooty first) and body.num_hinges actuators.
  static absl::StatusOr<std::unique_ptr<PlanarRunnerEnv>> Create(PlanarRunnerBody body,
                                                                 const std::string& xml);

  // The compiled model for a complete, validated context (spec order).
  absl::StatusOr<MjModelPtr> BuildModel(const Context& context) const override;

  // The body's healthy test of the current state.
  bool IsHealthy() const;

 protected:
  absl::Status InitializeEpisode(const mjModel& model, const Context& context, Rng& rng,
                                 mjData& data) const override;
  // Also records rootx before the step, for the forward reward.
  void BeforeStep(absl::Span<const double> action, mjData& data) const override;
  void Observe(const mjModel& model, const mjData& data, absl::Span<double> out) const override;
  double Reward(const mjModel& model, const mjData& data) const override;

 private:
  PlanarRunnerEnv(PlanarRunnerBody body, MjModelPtr base);

  bool IsHealthy(const mjData& data) const;

  const PlanarRunnerBody body_;
  const int num_joints_;  // body_.num_hinges + 3: nq == nv
  MjModelPtr base_;       // the compiled MJCF, default context
  // rootx before the running step: written by BeforeStep, read by Reward of the same Step
  mutable double x_before_ = 0.0;
};

// The env of `body` on the MJCF at `runfile` (a runfiles path), default context. NotFound if it
// is not in the runfiles; InvalidArgument as Create.
absl::StatusOr<std::unique_ptr<PlanarRunnerEnv>> MakePlanarRunner(const PlanarRunnerBody& body,
                                                                  const std::string& runfile);

}  // namespace ctxrl::envs::mujoco

#endif  // CTXRL_ENVS_MUJOCO_PLANAR_RUNNER_H_
