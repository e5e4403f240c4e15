// File: envs/mujoco/hopper.h
//
// One-legged hopper (Gymnasium `Hopper-v5`), registered as "hopper": a planar runner
// (planar_runner.h: physics, contexts, observation, reward, initial state) with three hinges
// (thigh, leg, foot), motor gears of 200 N m, and Gymnasium's hopper healthy test below.
// walker2d's torso and one of its legs with a longer foot, other joint damping and contacts.
// Model: hopper.xml. Observation [11], action [3].
#ifndef CTXRL_ENVS_MUJOCO_HOPPER_H_
#define CTXRL_ENVS_MUJOCO_HOPPER_H_

#include <memory>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "envs/env.h"
#include "envs/mujoco/planar_runner.h"

namespace ctxrl::envs::mujoco {

inline constexpr char kHopperRunfile[] = "ctxrl/envs/mujoco/hopper.xml";

// Gymnasium's healthy test of the state `qpos` [6] and `qvel` [6] (unclipped): every element of
// the state after rootx and rootz (qpos[2..5], then all of qvel, the forward speed included) in
// (-100, 100), the torso height qpos[1] > 0.7 m and its angle qpos[2] in (-0.2, 0.2) rad, all
// strict. REQUIRES: qpos.size() == qvel.size() == 6.
bool HopperIsHealthy(absl::Span<const double> qpos, absl::Span<const double> qvel);

PlanarRunnerBody HopperBody();

// The registered "hopper": hopper.xml from the runfiles, default context. NotFound if the MJCF
// is not in the runfiles; InvalidArgument if it does not compile.
absl::StatusOr<std::unique_ptr<Env>> MakeHopper();

}  // namespace ctxrl::envs::mujoco

#endif  // CTXRL_ENVS_MUJOCO_HOPPER_H_
