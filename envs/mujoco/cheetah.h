// File: envs/mujoco/cheetah.h
//
// Planar half-cheetah, run task (dm_control suite `cheetah.run`, with the morphology context of
// the authors' later release; docs/environments.md), registered as "cheetah_run". Model:
// cheetah.xml.
//
// Physics: Euler at 0.01 s, one MuJoCo step per 0.01 s control step, 1000 steps (10 s), never
// terminates (truncated).
//
// Contexts (in this order):
//   length         L, default 1, domain [kMinLength, kMaxLength] = [0.1, 2.0]: the legs scale
//                  uniformly in the x-z plane (the six leg capsules' centres and half-lengths,
//                  the shin and foot bodies' positions; radii, orientations and the hips stay),
//                  regenerated into the MJCF text and recompiled, so masses and inertias follow
//                  (and, the total mass being fixed at 14 kg, the torso gets lighter as the legs
//                  grow). The context sets span [0.4, 1.6]; the domain's ends are where the
//                  cheetah stays simulable (docs/environments.md).
//   action_factor  -1 or +1, default +1: ctrl = action_factor * clip(action, -1, 1) on all six
//                  motors.
//
// Observation [17] (dm_control's keys in sorted order): position [8] = qpos without rootx
//   (rootz in m; rooty, bthigh, bshin, bfoot, fthigh, fshin, ffoot in rad), velocity [9] = qvel
//   (rootx, rootz in m/s; the rest in rad/s).
// Action [6]: motor controls (bthigh, bshin, bfoot, fthigh, fshin, ffoot) in [-1, 1]; torque =
//   gear * ctrl with gears 120, 90, 60, 90, 60, 30 N m.
// Reward, in [0, 1]: tol(v, bounds [10, inf), margin 10, linear, value_at_margin 0) =
//   clip(v / 10, 0, 1), v the x velocity (m/s) of the whole cheetah's centre of mass (the
//   torso's subtree), measured after the step. Episode return in [0, 1000].
// Initial state (dm_control's): each of the six leg hinges uniform in its range, in that order,
//   the root joints at 0 and everything at rest; then kSettleSteps = 200 MuJoCo steps with zero
//   control (2 s) let the cheetah fall and settle, and the clock is reset to 0. The settling
//   follows dm_control's step for step, including its first step's use of the derived
//   quantities of the pose before the draw (cheetah.cc).
#ifndef CTXRL_ENVS_MUJOCO_CHEETAH_H_
#define CTXRL_ENVS_MUJOCO_CHEETAH_H_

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

class CheetahEnv : public MujocoEnv {
 public:
  static constexpr char kRunfile[] = "ctxrl/envs/mujoco/cheetah.xml";
  static constexpr double kControlTimestep = 0.01;  // s
  static constexpr int kMaxEpisodeSteps = 1000;
  static constexpr int kSettleSteps = 200;   // MuJoCo steps at reset
  static constexpr double kRunSpeed = 10.0;  // m/s: the reward is 1 at or above it
  static constexpr double kMinLength = 0.1;  // the length context's domain
  static constexpr double kMaxLength = 2.0;

  // The six leg segments, in joint (and action) order; each names a body, its hinge, its geom
  // and its motor.
  static constexpr const char* kLegs[6] = {"bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot"};

  // The env on the MJCF document `xml` (cheetah.xml's text or a test variant), default context.
  // InvalidArgument with MuJoCo's message if it does not compile, or if it lacks the scaled
  // attributes (pos and size of the six leg geoms, pos of the shin and foot bodies: NotFound
  // then), the "torso_subtreelinvel" sensor, or the 9 single-dof joints (3 root, 6 leg hinges,
  // limited) and 6 actuators.
  static absl::StatusOr<std::unique_ptr<CheetahEnv>> Create(std::string xml);

  // The compiled model for a complete, validated cheetah context (spec order). InvalidArgument
  // naming the length and carrying MuJoCo's message if the scaled MJCF does not compile.
  absl::StatusOr<MjModelPtr> BuildModel(const Context& context) const override;

 protected:
  // Draws the leg angles and settles; Internal (naming the settling step and MuJoCo's
  // warning) if the simulation fails while settling.
  absl::Status InitializeEpisode(const mjModel& model, const Context& context, Rng& rng,
                                 mjData& data) const override;
  void BeforeStep(absl::Span<const double> action, mjData& data) const override;
  void SetEpisodeContext(const Context& context) override;
  void Observe(const mjModel& model, const mjData& data, absl::Span<double> out) const override;
  double Reward(const mjModel& model, const mjData& data) const override;

 private:
  explicit CheetahEnv(std::string xml);

  std::string xml_;
  // the scaled attributes as the MJCF gives them (L = 1): the leg geoms' pos and size, in
  // kLegs order, and the pos of the bodies kLegs[1, 2, 4, 5] (the shins and feet)
  std::array<std::array<double, 3>, 6> geom_pos_{};
  std::array<std::array<double, 2>, 6> geom_size_{};
  std::array<std::array<double, 3>, 4> body_pos_{};
  int com_velocity_address_ = -1;  // sensordata index of torso_subtreelinvel (x)
  double action_factor_ = 1.0;     // of the running episode
};

// The registered "cheetah_run": cheetah.xml from the runfiles, default context. NotFound if
// the MJCF is not in the runfiles; InvalidArgument if it does not compile.
absl::StatusOr<std::unique_ptr<Env>> MakeCheetahRun();

}  // namespace ctxrl::envs::mujoco

#endif  // CTXRL_ENVS_MUJOCO_CHEETAH_H_
