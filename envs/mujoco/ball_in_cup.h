// File: envs/mujoco/ball_in_cup.h
//
// Ball in cup, catch task (dm_control suite `ball_in_cup.catch`, DMASH
// `dmash/envs/dmc/ball_in_cup.py`; docs/environments.md), registered as "ball_in_cup".
// Model: ball_in_cup.xml.
//
// Physics: MuJoCo's default Euler at 0.002 s, 10 MuJoCo steps per 0.02 s control step, 1000
// steps (20 s), never terminates (truncated). The string is a MuJoCo tendon limit, a soft
// constraint: the ball-to-cup distance can exceed the string length by a few millimetres
// while the string is jerked taut.
//
// Contexts (Table 1 order):
//   gravity   g in m/s^2, default 9.81, domain [0, inf): opt.gravity = (0, 0, -g) on the
//             compiled model.
//   distance  string length d in m, default 0.3, domain [0.05, 0.9]: tendon range [0, d] and
//             the ball body raised by 0.3 - d (so the ball hanging at rest is d - 0.008 m below
//             the string's cup end, as at the default), then recompiled. Below 0.05 m the ball
//             cannot hang below the cup without touching it; above 0.9 m most of the ball's start
//             region lies under the floor. As in the reference, a start drawn farther
//             than d from the cup (for d < ~0.3) is pulled in by the string in the first steps.
//
// Observation [8] (dm_control's keys in sorted order): position = qpos (cup_x, cup_z, ball_x,
//   ball_z; m, relative to the bodies' rest positions), velocity = qvel (m/s, same order).
// Action [2]: cup motor controls (x, z) in [-1, 1]; force = 5 N per unit.
// Reward: 1 if the ball's centre is within 0.025 m of the cup's target centre (0.05 m above
//   the cup's bottom) in both x and z (target half-size 0.05 minus the ball radius), else 0.
// Initial state: cup at rest at its origin; ball_x ~ U(-0.2, 0.2), ball_z ~ U(0.2, 0.5),
//   redrawn until nothing touches (FailedPrecondition from Reset after 1000 draws).
#ifndef CTXRL_ENVS_MUJOCO_BALL_IN_CUP_H_
#define CTXRL_ENVS_MUJOCO_BALL_IN_CUP_H_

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

class BallInCupEnv : public MujocoEnv {
 public:
  static constexpr char kRunfile[] = "ctxrl/envs/mujoco/ball_in_cup.xml";
  static constexpr double kControlTimestep = 0.02;  // s
  static constexpr int kMaxEpisodeSteps = 1000;
  static constexpr int kMaxInitialDraws = 1000;

  // The env on the MJCF document `xml` (ball_in_cup.xml's text or a test variant), default
  // context. InvalidArgument with MuJoCo's message if it does not compile or lacks the ball,
  // the cup's target site or the string.
  static absl::StatusOr<std::unique_ptr<BallInCupEnv>> Create(std::string xml);

  // The compiled model for a complete, validated ball_in_cup context (spec order).
  absl::StatusOr<MjModelPtr> BuildModel(const Context& context) const override;

 protected:
  absl::Status InitializeEpisode(const mjModel& model, const Context& context, Rng& rng,
                                 mjData& data) const override;
  void BeforeStep(absl::Span<const double> action, mjData& data) const override;
  void Observe(const mjModel& model, const mjData& data, absl::Span<double> out) const override;
  double Reward(const mjModel& model, const mjData& data) const override;

 private:
  explicit BallInCupEnv(std::string xml);

  std::string xml_;
  double ball_body_z_ = 0.0;  // the ball body's z in the MJCF, at distance 0.3
  int ball_body_ = -1;
  int ball_geom_ = -1;
  int target_site_ = -1;
};

// The registered "ball_in_cup": ball_in_cup.xml from the runfiles, default context. NotFound if
// the MJCF is not in the runfiles; InvalidArgument if it does not compile.
absl::StatusOr<std::unique_ptr<Env>> MakeBallInCup();

}  // namespace ctxrl::envs::mujoco

#endif  // CTXRL_ENVS_MUJOCO_BALL_IN_CUP_H_
