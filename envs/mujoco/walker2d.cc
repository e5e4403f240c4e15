#include "envs/mujoco/walker2d.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "base/rng.h"
#include "base/status_macros.h"
#include "envs/env.h"
#include "envs/mujoco/model.h"
#include "envs/mujoco/mujoco_env.h"
#include "envs/registry.h"

namespace ctxrl::envs::mujoco {
namespace {

constexpr int kGravity = 0;  // indices into the complete context (spec order)
constexpr int kActuatorStrength = 1;
constexpr double kInf = std::numeric_limits<double>::infinity();

EnvSpec MakeSpec() {
  EnvSpec spec;
  spec.name = "walker2d";
  spec.observation = {17, std::vector<double>(17, -kInf), std::vector<double>(17, kInf)};
  // the velocities are clipped
  for (int i = 8; i < 17; ++i) {
    spec.observation.minimum[i] = -Walker2dEnv::kVelocityClip;
    spec.observation.maximum[i] = Walker2dEnv::kVelocityClip;
  }
  spec.action = {6, std::vector<double>(6, -1.0), std::vector<double>(6, 1.0)};
  spec.max_episode_steps = Walker2dEnv::kMaxEpisodeSteps;
  spec.context_parameters = {
      ContextParameter{"gravity", 9.81, 0.0, kInf, false, {}},
      ContextParameter{"actuator_strength", 1.0, 0.0, kInf, /*min_exclusive=*/true, {}},
  };
  return spec;
}

}  // namespace

Walker2dEnv::Walker2dEnv(MjModelPtr base)
    : MujocoEnv(MakeSpec(), kControlTimestep), base_(std::move(base)) {}

absl::StatusOr<std::unique_ptr<Walker2dEnv>> Walker2dEnv::Create(const std::string& xml) {
  CTXRL_ASSIGN_OR_RETURN(MjModelPtr base, LoadModelFromString(xml));
  // Observe and Reward index qpos / qvel directly: rootx, rootz, rooty, then six hinges
  bool layout = base->nq == 9 && base->nv == 9 && base->njnt == 9 && base->nu == 6;
  const char* roots[3] = {"rootx", "rootz", "rooty"};
  for (int j = 0; layout && j < 3; ++j) {
    layout = mj_name2id(base.get(), mjOBJ_JOINT, roots[j]) == j && base->jnt_qposadr[j] == j;
  }
  if (!layout) {
    return absl::InvalidArgumentError(absl::StrCat(
        "walker2d MJCF must have 9 single-dof joints, rootx, rootz and rooty first, and 6 "
        "actuators; has nq ",
        base->nq, ", nv ", base->nv, ", ", base->nu, " actuators"));
  }
  std::unique_ptr<Walker2dEnv> env(new Walker2dEnv(std::move(base)));
  CTXRL_RETURN_IF_ERROR(env->Initialize());
  return env;
}

absl::StatusOr<MjModelPtr> Walker2dEnv::BuildModel(const Context& context) const {
  // gravity and gear enter the dynamics directly: edit a copy of the compiled model, as the
  // reference edits its model after compiling
  MjModelPtr model = CopyModel(*base_);
  model->opt.gravity[0] = 0.0;
  model->opt.gravity[1] = 0.0;
  model->opt.gravity[2] = -context.values[kGravity].second;
  const double strength = context.values[kActuatorStrength].second;
  for (int i = 0; i < model->nu; ++i) model->actuator_gear[6 * i] *= strength;  // (nu x 6)
  // keep the derived constants (actuator_acc0 ...) those of the edited model
  MjDataPtr scratch = MakeData(*model);
  mj_setConst(model.get(), scratch.get());
  return model;
}

bool Walker2dEnv::IsHealthy(double z, double angle) {
  return 0.8 < z && z < 2.0 && -1.0 < angle && angle < 1.0;
}

absl::Status Walker2dEnv::InitializeEpisode(const mjModel& model, const Context& context, Rng& rng,
                                            mjData& data) const {
  // Gymnasium's reset_model: one draw for all of qpos, then one for all of qvel
  for (int i = 0; i < model.nq; ++i) {
    data.qpos[i] = model.qpos0[i] + rng.Uniform(-kResetNoise, kResetNoise);
  }
  for (int i = 0; i < model.nv; ++i) data.qvel[i] = rng.Uniform(-kResetNoise, kResetNoise);
  return absl::OkStatus();
}

void Walker2dEnv::BeforeStep(absl::Span<const double> action, mjData& data) const {
  x_before_ = data.qpos[0];
  for (size_t i = 0; i < 6; ++i) data.ctrl[i] = action[i];
}

void Walker2dEnv::Observe(const mjModel& model, const mjData& data, absl::Span<double> out) const {
  for (int i = 0; i < 8; ++i) out[i] = data.qpos[1 + i];  // without rootx
  for (int i = 0; i < 9; ++i) out[8 + i] = std::clamp(data.qvel[i], -kVelocityClip, kVelocityClip);
}

double Walker2dEnv::Reward(const mjModel& model, const mjData& data) const {
  // RK4 leaves qpos and ctrl current (mujoco_env.h)
  const double forward = (data.qpos[0] - x_before_) / kControlTimestep;
  const double healthy = IsHealthy(data.qpos[1], data.qpos[2]) ? kHealthyReward : 0.0;
  double control = 0.0;
  for (int i = 0; i < 6; ++i) control += data.ctrl[i] * data.ctrl[i];
  return forward + healthy - kControlCostWeight * control;
}

absl::StatusOr<std::unique_ptr<Env>> MakeWalker2d() {
  CTXRL_ASSIGN_OR_RETURN(std::string xml, ReadRunfile(Walker2dEnv::kRunfile));
  CTXRL_ASSIGN_OR_RETURN(std::unique_ptr<Walker2dEnv> env, Walker2dEnv::Create(xml));
  return std::unique_ptr<Env>(std::move(env));
}

CTXRL_REGISTER_ENV("walker2d", [] { return MakeWalker2d(); });

}  // namespace ctxrl::envs::mujoco
