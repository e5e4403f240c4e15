// File: envs/mujoco/reacher.h
//
// Two-link planar reacher, easy and hard (dm_control suite `reacher.easy` / `reacher.hard`, with
// the morphology context of the authors' later release; docs/environments.md), registered as
// "reacher_easy" and "reacher_hard". Model: reacher.xml.
//
// Physics: Euler at 0.02 s, contacts disabled, one MuJoCo step per 0.02 s control step, 1000
// steps (20 s), never terminates (truncated).
//
// Contexts (in this order):
//   length         L, default 1, domain [0.1, 2.0]: the arm and the hand scale along their
//                  length (arm capsule 0.12 L, hand body at 0.12 L, hand capsule 0.1 L, finger
//                  body at 0.12 L; radii unchanged), regenerated into the MJCF text and
//                  recompiled, so masses and inertias follow. The context sets span [0.4, 1.6];
//                  below 0.1 the hand would be shorter than it is thick, and above 2.0 (reach
//                  0.48 m) the arm dwarfs the target region (radius <= 0.2 m).
//   action_factor  -1 or +1, default +1: ctrl = action_factor * clip(action, -1, 1) on both
//                  motors.
//
// Observation [6] (dm_control's keys in sorted order): position = qpos (shoulder, wrist; rad),
//   to_target = target xy - finger xy (m, world frame, from the geoms' positions after the
//   step), velocity = qvel (rad/s).
// Action [2]: motor controls (shoulder, wrist) in [-1, 1]; torque = 0.05 N m per unit.
// Reward: 1 if the finger-to-target distance in the plane is at most the target radius plus the
//   finger radius (0.05 + 0.01 easy, 0.015 + 0.01 hard), else 0 (dm_control's tolerance with
//   bounds [0, radii] and margin 0). Episode return in [0, 1000].
// Initial state, drawn in this order: shoulder ~ U(-pi, pi), wrist ~ U(-160, 160) degrees (in
//   rad), both at rest; target angle a ~ U(0, 2 pi), radius r ~ U(0.05, 0.20) m, target at
//   (r sin a, r cos a) in the plane. The target is a mocap body (reacher.xml says why), so it
//   is part of the state and the compiled model stays the context's.
#ifndef CTXRL_ENVS_MUJOCO_REACHER_H_
#define CTXRL_ENVS_MUJOCO_REACHER_H_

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

// The two tasks differ only in the target's radius.
enum class ReacherVariant { kEasy, kHard };

// "reacher_easy" / "reacher_hard".
const char* ReacherVariantName(ReacherVariant variant);
// The target sphere's radius in m: 0.05 (easy), 0.015 (hard).
double ReacherTargetRadius(ReacherVariant variant);

class ReacherEnv : public MujocoEnv {
 public:
  static constexpr char kRunfile[] = "ctxrl/envs/mujoco/reacher.xml";
  static constexpr double kControlTimestep = 0.02;  // s
  static constexpr int kMaxEpisodeSteps = 1000;
  static constexpr double kMinLength = 0.1;  // the length context's domain
  static constexpr double kMaxLength = 2.0;

  // The env of `variant` on the MJCF document `xml` (reacher.xml's text or a test variant),
  // default context. InvalidArgument with MuJoCo's message if it does not compile, or if it
  // lacks the scaled elements (geoms arm, hand; bodies hand, finger with a fromto / pos), the
  // finger geom, the mocap body "target" with its geom, 2 joints or 2 actuators.
  static absl::StatusOr<std::unique_ptr<ReacherEnv>> Create(std::string xml,
                                                            ReacherVariant variant);

  // The compiled model for a complete, validated reacher context (spec order). InvalidArgument
  // naming the length and carrying MuJoCo's message if the scaled MJCF does not compile.
  absl::StatusOr<MjModelPtr> BuildModel(const Context& context) const override;

 protected:
  absl::Status InitializeEpisode(const mjModel& model, const Context& context, Rng& rng,
                                 mjData& data) const override;
  void BeforeStep(absl::Span<const double> action, mjData& data) const override;
  void SetEpisodeContext(const Context& context) override;
  void Observe(const mjModel& model, const mjData& data, absl::Span<double> out) const override;
  double Reward(const mjModel& model, const mjData& data) const override;

 private:
  ReacherEnv(std::string xml, ReacherVariant variant);

  std::string xml_;
  double target_radius_;
  // the scaled attributes as the MJCF gives them (L = 1)
  std::array<double, 6> arm_fromto_{};
  std::array<double, 6> hand_fromto_{};
  std::array<double, 3> hand_pos_{};
  std::array<double, 3> finger_pos_{};
  // ids, the same in every context's model
  int finger_geom_ = -1;
  int target_geom_ = -1;
  int target_mocap_ = -1;  // index into mjData.mocap_pos
  double action_factor_ = 1.0;  // of the running episode
};

// The registered "reacher_easy" / "reacher_hard": reacher.xml from the runfiles, default
// context. NotFound if the MJCF is not in the runfiles; InvalidArgument if it does not compile.
absl::StatusOr<std::unique_ptr<Env>> MakeReacher(ReacherVariant variant);

}  // namespace ctxrl::envs::mujoco

#endif  // CTXRL_ENVS_MUJOCO_REACHER_H_
