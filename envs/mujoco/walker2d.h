// File: envs/mujoco/walker2d.h
//
// Planar biped (Gymnasium `Walker2d-v5`), registered as "walker2d": a planar runner
// (planar_runner.h: physics, contexts, observation, reward, initial state) with six hinges
// (thigh, leg, foot, thigh_left, leg_left, foot_left), motor gears of 100 N m, and healthy while
// 0.8 < rootz < 2 and -1 < rooty < 1 (strict). Not the paper's "walker" (dm_control's
// walker.walk, walker.h): a different model, observation and reward. Model: walker2d.xml.
// Observation [17], action [6].
#ifndef CTXRL_ENVS_MUJOCO_WALKER2D_H_
#define CTXRL_ENVS_MUJOCO_WALKER2D_H_

#include <memory>

#include "absl/status/statusor.h"
#include "envs/env.h"
#include "envs/mujoco/planar_runner.h"

namespace ctxrl::envs::mujoco {

inline constexpr char kWalker2dRunfile[] = "ctxrl/envs/mujoco/walker2d.xml";

// Whether a state with torso height `z` (rootz, m) and angle `angle` (rooty, rad) is healthy:
// 0.8 < z < 2 and -1 < angle < 1.
bool Walker2dIsHealthy(double z, double angle);

PlanarRunnerBody Walker2dBody();

// The registered "walker2d": walker2d.xml from the runfiles, default context. NotFound if the
// MJCF is not in the runfiles; InvalidArgument if it does not compile.
absl::StatusOr<std::unique_ptr<Env>> MakeWalker2d();

}  // namespace ctxrl::envs::mujoco

#endif  // CTXRL_ENVS_MUJOCO_WALKER2D_H_
