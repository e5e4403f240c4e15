// File: envs/mujoco/walker.h
//
// Planar walker, walk task (dm_control suite `walker.walk`, DMASH `dmash/envs/dmc/walker.py`;
// docs/environments.md), registered as "walker". Model: walker.xml.
//
// Physics: Euler at 0.0025 s, 10 MuJoCo steps per 0.025 s control step, 1000 steps (25 s),
// never terminates (truncated).
//
// Contexts (Table 1 order), applied to the compiled model:
//   gravity            g in m/s^2, default 9.81, domain [0, inf): opt.gravity = (0, 0, -g).
//   actuator_strength  default 1, domain (0, inf): every actuator's gear = base gear * strength
//                      (hips 100, knees 50, ankles 20 at strength 1), so the joint torque is
//                      gear * strength * ctrl N m.
//
// Observation [24] (dm_control's keys in sorted order): height [1] = torso z (m);
//   orientations [14] = (xx, xz) of the rotation matrix of each body torso, right_thigh,
//   right_leg, right_foot, left_thigh, left_leg, left_foot; velocity [9] = qvel (rootz, rootx
//   in m/s; rooty and the six joints right_hip, right_knee, right_ankle, left_hip, left_knee,
//   left_ankle in rad/s).
// Action [6]: motor controls (right hip, knee, ankle, left hip, knee, ankle) in [-1, 1].
// Reward, in [0, 1]: stand * (5 * move + 1) / 6 with
//   standing = tol(torso z, bounds [1.2, inf), margin 0.6), upright = (1 + torso zz) / 2,
//   stand = (3 * standing + upright) / 4,
//   move = tol(centre-of-mass x velocity, bounds [1, inf), margin 0.5, linear,
//              value_at_margin 0.5).
// Initial state: every limited hinge uniform in its range, the unlimited rooty uniform in
// [-pi, pi); rootz and rootx stay 0 (the torso starts at 1.3 m); velocities 0.
#ifndef CTXRL_ENVS_MUJOCO_WALKER_H_
#define CTXRL_ENVS_MUJOCO_WALKER_H_

#include <mujoco/mujoco.h>

#include <array>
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

class WalkerEnv : public MujocoEnv {
 public:
  static constexpr char kRunfile[] = "ctxrl/envs/mujoco/walker.xml";
  static constexpr double kControlTimestep = 0.025;  // s
  static constexpr int kMaxEpisodeSteps = 1000;

  // The env on the MJCF document `xml` (walker.xml's text or a test variant), default context.
  // InvalidArgument with MuJoCo's message if it does not compile or lacks the walker's bodies,
  // 9 degrees of freedom, 6 actuators or the "torso_subtreelinvel" sensor.
  static absl::StatusOr<std::unique_ptr<WalkerEnv>> Create(const std::string& xml);

  // The compiled model for a complete, validated walker context (spec order).
  absl::StatusOr<MjModelPtr> BuildModel(const Context& context) const override;

 protected:
  absl::Status InitializeEpisode(const mjModel& model, const Context& context, Rng& rng,
                                 mjData& data) const override;
  void BeforeStep(absl::Span<const double> action, mjData& data) const override;
  void Observe(const mjModel& model, const mjData& data, absl::Span<double> out) const override;
  double Reward(const mjModel& model, const mjData& data) const override;

 private:
  explicit WalkerEnv(MjModelPtr base);

  MjModelPtr base_;                // compiled walker.xml, default context
  std::array<int, 7> bodies_{};    // torso, right_thigh, ..., left_foot
  int com_velocity_address_ = -1;  // sensordata index of torso_subtreelinvel
};

// The registered "walker": walker.xml from the runfiles, default context. NotFound if the MJCF
// is not in the runfiles; InvalidArgument if it does not compile.
absl::StatusOr<std::unique_ptr<Env>> MakeWalker();

}  // namespace ctxrl::envs::mujoco

#endif  // CTXRL_ENVS_MUJOCO_WALKER_H_
