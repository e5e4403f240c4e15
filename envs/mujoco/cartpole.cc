#include "envs/mujoco/cartpole.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "base/check.h"
#include "base/rng.h"
#include "base/status_macros.h"
#include "envs/env.h"
#include "envs/mujoco/internal/mjcf_edit.h"
#include "envs/mujoco/model.h"
#include "envs/mujoco/mujoco_env.h"
#include "envs/mujoco/tolerance.h"
#include "envs/registry.h"

namespace ctxrl::envs::mujoco {
namespace {

constexpr int kLength = 0;  // indices into the complete context (spec order)
constexpr int kActionFactor = 1;

EnvSpec MakeSpec() {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  EnvSpec spec;
  spec.name = "cartpole";
  spec.observation = {5, std::vector<double>(5, -kInf), std::vector<double>(5, kInf)};
  spec.action = {1, {-1.0}, {1.0}};
  spec.max_episode_steps = CartpoleEnv::kMaxEpisodeSteps;
  spec.context_parameters = {
      ContextParameter{"length", 0.5, 0.0, kInf, /*min_exclusive=*/true, {}},
      ContextParameter{"action_factor", 1.0, -1.0, 1.0, false, {-1.0, 1.0}},
  };
  return spec;
}

}  // namespace

CartpoleEnv::CartpoleEnv(std::string xml)
    : MujocoEnv(MakeSpec(), kControlTimestep), xml_(std::move(xml)) {}

absl::StatusOr<std::unique_ptr<CartpoleEnv>> CartpoleEnv::Create(std::string xml) {
  std::unique_ptr<CartpoleEnv> env(new CartpoleEnv(std::move(xml)));
  CTXRL_RETURN_IF_ERROR(env->Initialize());
  const int pole_body = mj_name2id(&env->context_model(), mjOBJ_BODY, "pole_1");
  if (pole_body < 0 || env->context_model().nq != 2 || env->context_model().nu != 1) {
    return absl::InvalidArgumentError(
        "cartpole MJCF must have a body 'pole_1', 2 joints (slider, hinge) and 1 actuator");
  }
  return env;
}

absl::StatusOr<MjModelPtr> CartpoleEnv::BuildModel(const Context& context) const {
  const double length = context.values[kLength].second;
  // geometry change: recompile so the inertia follows the new pole at the same mass
  CTXRL_ASSIGN_OR_RETURN(
      std::string xml,
      internal::SetMjcfAttribute(xml_, "geom", "pole_1", "fromto",
                                 internal::MjcfNumbers({0, 0, 0, 0, 0, 2.0 * length})));
  return LoadModelFromString(xml);
}

void CartpoleEnv::SetEpisodeContext(const Context& context) {
  action_factor_ = context.values[kActionFactor].second;
}

absl::Status CartpoleEnv::InitializeEpisode(const mjModel& model, const Context& context, Rng& rng,
                                            mjData& data) const {
  data.qpos[0] = rng.Uniform(-0.1, 0.1);      // slider
  data.qpos[1] = rng.Uniform(-0.034, 0.034);  // hinge
  for (int i = 0; i < model.nv; ++i) data.qvel[i] = 0.01 * rng.Normal();
  return absl::OkStatus();
}

void CartpoleEnv::BeforeStep(absl::Span<const double> action, mjData& data) const {
  data.ctrl[0] = action_factor_ * action[0];
}

// The cart only translates, so the pole's world rotation is the hinge angle alone: its xmat zz
// and xz are cos and sin of qpos[1] (RK4 leaves xmat at the last stage, see mujoco_env.h).
void CartpoleEnv::Observe(const mjModel& model, const mjData& data, absl::Span<double> out) const {
  out[0] = data.qpos[0];
  out[1] = std::cos(data.qpos[1]);
  out[2] = std::sin(data.qpos[1]);
  out[3] = data.qvel[0];
  out[4] = data.qvel[1];
}

double CartpoleEnv::Reward(const mjModel& model, const mjData& data) const {
  const double upright = (std::cos(data.qpos[1]) + 1.0) / 2.0;
  const double centered = (1.0 + Tolerance(data.qpos[0], {0.0, 0.0}, /*margin=*/2.0)) / 2.0;
  const double small_control =
      (4.0 + Tolerance(data.ctrl[0], {0.0, 0.0}, /*margin=*/1.0, Sigmoid::kQuadratic,
                       /*value_at_margin=*/0.0)) /
      5.0;
  const double small_velocity = (1.0 + Tolerance(data.qvel[1], {0.0, 0.0}, /*margin=*/5.0)) / 2.0;
  return upright * small_control * small_velocity * centered;
}

absl::StatusOr<std::unique_ptr<Env>> MakeCartpole() {
  CTXRL_ASSIGN_OR_RETURN(std::string xml, ReadRunfile(CartpoleEnv::kRunfile));
  CTXRL_ASSIGN_OR_RETURN(std::unique_ptr<CartpoleEnv> env, CartpoleEnv::Create(std::move(xml)));
  return std::unique_ptr<Env>(std::move(env));
}

CTXRL_REGISTER_ENV("cartpole", [] { return MakeCartpole(); });

}  // namespace ctxrl::envs::mujoco
