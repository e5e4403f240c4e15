#include "envs/mujoco/hopper.h"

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
#include "absl/types/span.h"
#include "base/check.h"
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
  spec.name = "hopper";
  spec.observation = {11, std::vector<double>(11, -kInf), std::vector<double>(11, kInf)};
  // the velocities are clipped
  for (int i = 5; i < 11; ++i) {
    spec.observation.minimum[i] = -HopperEnv::kVelocityClip;
    spec.observation.maximum[i] = HopperEnv::kVelocityClip;
  }
  spec.action = {3, std::vector<double>(3, -1.0), std::vector<double>(3, 1.0)};
  spec.max_episode_steps = HopperEnv::kMaxEpisodeSteps;
  spec.context_parameters = {
      ContextParameter{"gravity", 9.81, 0.0, kInf, false, {}},
      ContextParameter{"actuator_strength", 1.0, 0.0, kInf, /*min_exclusive=*/true, {}},
  };
  return spec;
}

}  // namespace

HopperEnv::HopperEnv(MjModelPtr base)
    : MujocoEnv(MakeSpec(), kControlTimestep), base_(std::move(base)) {}

absl::StatusOr<std::unique_ptr<HopperEnv>> HopperEnv::Create(const std::string& xml) {
  CTXRL_ASSIGN_OR_RETURN(MjModelPtr base, LoadModelFromString(xml));
  // Observe, Reward and IsHealthy index qpos / qvel directly: rootx, rootz, rooty, then three
  // hinges
  bool layout = base->nq == 6 && base->nv == 6 && base->njnt == 6 && base->nu == 3;
  const char* roots[3] = {"rootx", "rootz", "rooty"};
  for (int j = 0; layout && j < 3; ++j) {
    layout = mj_name2id(base.get(), mjOBJ_JOINT, roots[j]) == j && base->jnt_qposadr[j] == j;
  }
  if (!layout) {
    return absl::InvalidArgumentError(absl::StrCat(
        "hopper MJCF must have 6 single-dof joints, rootx, rootz and rooty first, and 3 "
        "actuators; has nq ",
        base->nq, ", nv ", base->nv, ", ", base->nu, " actuators"));
  }
  std::unique_ptr<HopperEnv> env(new HopperEnv(std::move(base)));
  CTXRL_RETURN_IF_ERROR(env->Initialize());
  return env;
}

absl::StatusOr<MjModelPtr> HopperEnv::BuildModel(const Context& context) const {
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

bool HopperEnv::IsHealthy(absl::Span<const double> qpos, absl::Span<const double> qvel) {
  CTXRL_CHECK_EQ(qpos.size(), 6u);
  CTXRL_CHECK_EQ(qvel.size(), 6u);
  // Gymnasium's state_vector()[2:]: the state without rootx and rootz
  auto in_range = [](double x) { return -100.0 < x && x < 100.0; };
  const bool state = std::all_of(qpos.begin() + 2, qpos.end(), in_range) &&
                     std::all_of(qvel.begin(), qvel.end(), in_range);
  return state && qpos[1] > 0.7 && -0.2 < qpos[2] && qpos[2] < 0.2;
}

absl::Status HopperEnv::InitializeEpisode(const mjModel& model, const Context& context, Rng& rng,
                                          mjData& data) const {
  // Gymnasium's reset_model: one draw for all of qpos, then one for all of qvel
  for (int i = 0; i < model.nq; ++i) {
    data.qpos[i] = model.qpos0[i] + rng.Uniform(-kResetNoise, kResetNoise);
  }
  for (int i = 0; i < model.nv; ++i) data.qvel[i] = rng.Uniform(-kResetNoise, kResetNoise);
  return absl::OkStatus();
}

void HopperEnv::BeforeStep(absl::Span<const double> action, mjData& data) const {
  x_before_ = data.qpos[0];
  for (size_t i = 0; i < 3; ++i) data.ctrl[i] = action[i];
}

void HopperEnv::Observe(const mjModel& model, const mjData& data, absl::Span<double> out) const {
  for (int i = 0; i < 5; ++i) out[i] = data.qpos[1 + i];  // without rootx
  for (int i = 0; i < 6; ++i) out[5 + i] = std::clamp(data.qvel[i], -kVelocityClip, kVelocityClip);
}

double HopperEnv::Reward(const mjModel& model, const mjData& data) const {
  // RK4 leaves qpos, qvel and ctrl current (mujoco_env.h)
  const double forward = (data.qpos[0] - x_before_) / kControlTimestep;
  const bool healthy =
      IsHealthy(absl::MakeConstSpan(data.qpos, 6), absl::MakeConstSpan(data.qvel, 6));
  double control = 0.0;
  for (int i = 0; i < 3; ++i) control += data.ctrl[i] * data.ctrl[i];
  return forward + (healthy ? kHealthyReward : 0.0) - kControlCostWeight * control;
}

absl::StatusOr<std::unique_ptr<Env>> MakeHopper() {
  CTXRL_ASSIGN_OR_RETURN(std::string xml, ReadRunfile(HopperEnv::kRunfile));
  CTXRL_ASSIGN_OR_RETURN(std::unique_ptr<HopperEnv> env, HopperEnv::Create(xml));
  return std::unique_ptr<Env>(std::move(env));
}

CTXRL_REGISTER_ENV("hopper", [] { return MakeHopper(); });

}  // namespace ctxrl::envs::mujoco
