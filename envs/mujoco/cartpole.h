// File: envs/mujoco/cartpole.h
//
// Cart-pole balance (dm_control suite `cartpole.balance`, DMASH `dmash/envs/dmc/cartpole.py`;
// docs/environments.md), registered as "cartpole". Model: cartpole.xml.
//
// Physics: RK4 at 0.01 s, one MuJoCo step per control step, 1000 steps (10 s), never
// terminates (truncated). The motor pushes the cart with 10 N per unit of control.
//
// Contexts (Table 1 order):
//   length         pole half-length in m, default 0.5, domain (0, inf): the pole geom becomes
//                  `fromto="0 0 0 0 0 2*length"`; its mass stays 0.1 kg and the compiler
//                  derives its inertia from the new geometry.
//   action_factor  -1 or +1, default +1: ctrl = action_factor * clip(action, -1, 1).
//
// Observation [5] (dm_control's keys in sorted order, "position" then "velocity"):
//   [cart_x (m), cos(pole angle), sin(pole angle), cart_xdot (m/s), pole angular velocity
//   (rad/s)]; cos and sin of the hinge angle (0 rad = upright) equal dm_control's pole xmat zz
//   and xz, since the cart does not rotate.
// Action [1]: motor control in [-1, 1] (finite values outside are clipped).
// Reward, in [0, 1]: upright * small_control * small_velocity * centered with
//   upright = (cos + 1) / 2,  centered = (1 + tol(cart_x, margin 2)) / 2,
//   small_control = (4 + tol(ctrl, margin 1, quadratic, value_at_margin 0)) / 5,
//   small_velocity = (1 + tol(pole angular velocity, margin 5)) / 2   (tol: Tolerance, gaussian
//   unless stated, bounds [0, 0]).
// Initial state: cart_x ~ U(-0.1, 0.1) m, pole angle ~ U(-0.034, 0.034) rad, both velocities
// 0.01 * N(0, 1).
#ifndef CTXRL_ENVS_MUJOCO_CARTPOLE_H_
#define CTXRL_ENVS_MUJOCO_CARTPOLE_H_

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

class CartpoleEnv : public MujocoEnv {
 public:
  static constexpr char kRunfile[] = "ctxrl/envs/mujoco/cartpole.xml";
  static constexpr double kControlTimestep = 0.01;  // s
  static constexpr int kMaxEpisodeSteps = 1000;

  // The env on the MJCF document `xml` (the text of cartpole.xml, or a variant of it in
  // tests), under the default context. InvalidArgument with MuJoCo's message if it does not
  // compile or lacks the pole geom "pole_1".
  static absl::StatusOr<std::unique_ptr<CartpoleEnv>> Create(std::string xml);

  // The compiled model for a complete, validated cartpole context (spec order).
  absl::StatusOr<MjModelPtr> BuildModel(const Context& context) const override;

 protected:
  absl::Status InitializeEpisode(const mjModel& model, const Context& context, Rng& rng,
                                 mjData& data) const override;
  void BeforeStep(absl::Span<const double> action, mjData& data) const override;
  void SetEpisodeContext(const Context& context) override;
  void Observe(const mjModel& model, const mjData& data, absl::Span<double> out) const override;
  double Reward(const mjModel& model, const mjData& data) const override;

 private:
  explicit CartpoleEnv(std::string xml);

  std::string xml_;
  double action_factor_ = 1.0;  // of the running episode
};

// The registered "cartpole": cartpole.xml from the runfiles, default context. NotFound if the
// MJCF is not in the runfiles; InvalidArgument if it does not compile.
absl::StatusOr<std::unique_ptr<Env>> MakeCartpole();

}  // namespace ctxrl::envs::mujoco

#endif  // CTXRL_ENVS_MUJOCO_CARTPOLE_H_
