// File: envs/mujoco/tolerance.h
//
// dm_control's shaped-reward helper `rewards.tolerance` (dm_control/utils/rewards.py;
// docs/environments.md), used by the cartpole and walker rewards.
//
// Tolerance(x) is 1 when x lies in [lower, upper]. Outside, with margin 0 it is 0; with
// margin > 0 it decays with the distance to the nearest bound in units of `margin`,
// d = distance / margin, along a sigmoid that equals `value_at_margin` (v) at d = 1:
//   gaussian:  exp(-0.5 (d s)^2),              s = sqrt(-2 ln v)
//   linear:    1 - d (1 - v)          if d (1 - v) < 1,        else 0
//   quadratic: 1 - (d sqrt(1 - v))^2  if d sqrt(1 - v) < 1,    else 0
//
//   Tolerance(cart_x, {0, 0}, /*margin=*/2)                                   // gaussian
//   Tolerance(u, {0, 0}, /*margin=*/1, Sigmoid::kQuadratic, /*value_at_margin=*/0)
#ifndef CTXRL_ENVS_MUJOCO_TOLERANCE_H_
#define CTXRL_ENVS_MUJOCO_TOLERANCE_H_

namespace ctxrl::envs::mujoco {

enum class Sigmoid { kGaussian, kLinear, kQuadratic };

// The interval where the reward is 1. `upper` may be +infinity (walker's "at least 1.2 m").
struct ToleranceBounds {
  double lower = 0.0;
  double upper = 0.0;
};

// The tolerance reward of `x`, in [0, 1] (x in the units of the bounds and margin).
// REQUIRES: bounds.lower <= bounds.upper; margin >= 0; value_at_margin in (0, 1) for the
// gaussian and in [0, 1) for linear and quadratic (only checked when margin > 0). These are
// constants of a task, so a violation is a programming error (CTXRL_CHECK), as dm_control
// raises ValueError.
double Tolerance(double x, ToleranceBounds bounds, double margin = 0.0,
                 Sigmoid sigmoid = Sigmoid::kGaussian, double value_at_margin = 0.1);

}  // namespace ctxrl::envs::mujoco

#endif  // CTXRL_ENVS_MUJOCO_TOLERANCE_H_
