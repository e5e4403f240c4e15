#include "envs/mujoco/walker.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "base/check.h"
#include "base/rng.h"
#include "base/status_macros.h"
#include "envs/env.h"
#include "envs/mujoco/model.h"
#include "envs/mujoco/mujoco_env.h"
#include "envs/mujoco/tolerance.h"
#include "envs/registry.h"

namespace ctxrl::envs::mujoco {
namespace {

constexpr int kGravity = 0;  // indices into the complete context (spec order)
constexpr int kActuatorStrength = 1;
constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr const char* kBodies[7] = {"torso",      "right_thigh", "right_leg", "right_foot",
                                    "left_thigh", "left_leg",    "left_foot"};

EnvSpec MakeSpec() {
  EnvSpec spec;
  spec.name = "walker";
  spec.observation = {24, std::vector<double>(24, -kInf), std::vector<double>(24, kInf)};
  spec.action = {6, std::vector<double>(6, -1.0), std::vector<double>(6, 1.0)};
  spec.max_episode_steps = WalkerEnv::kMaxEpisodeSteps;
  spec.context_parameters = {
      ContextParameter{"gravity", 9.81, 0.0, kInf, false, {}},
      ContextParameter{"actuator_strength", 1.0, 0.0, kInf, /*min_exclusive=*/true, {}},
  };
  return spec;
}

}  // namespace

WalkerEnv::WalkerEnv(MjModelPtr base)
    : MujocoEnv(MakeSpec(), kControlTimestep), base_(std::move(base)) {}

absl::StatusOr<std::unique_ptr<WalkerEnv>> WalkerEnv::Create(const std::string& xml) {
  CTXRL_ASSIGN_OR_RETURN(MjModelPtr base, LoadModelFromString(xml));
  std::array<int, 7> bodies;
  for (int i = 0; i < 7; ++i) {
    bodies[i] = mj_name2id(base.get(), mjOBJ_BODY, kBodies[i]);
    if (bodies[i] < 0) {
      return absl::InvalidArgumentError(absl::StrCat("walker MJCF has no body '", kBodies[i], "'"));
    }
  }
  const int sensor = mj_name2id(base.get(), mjOBJ_SENSOR, "torso_subtreelinvel");
  if (base->nv != 9 || base->nu != 6 || sensor < 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "walker MJCF must have 9 dofs, 6 actuators and a 'torso_subtreelinvel' sensor; has ",
        base->nv, " dofs, ", base->nu, " actuators"));
  }
  const int address = base->sensor_adr[sensor];
  std::unique_ptr<WalkerEnv> env(new WalkerEnv(std::move(base)));
  env->bodies_ = bodies;
  env->com_velocity_address_ = address;
  CTXRL_RETURN_IF_ERROR(env->Initialize());
  return env;
}

absl::StatusOr<MjModelPtr> WalkerEnv::BuildModel(const Context& context) const {
  // gravity and gear enter the dynamics directly: an edited copy of the compiled model
  return WithGravityAndGearScale(*base_, context.values[kGravity].second,
                                 context.values[kActuatorStrength].second);
}

absl::Status WalkerEnv::InitializeEpisode(const mjModel& model, const Context& context, Rng& rng,
                                          mjData& data) const {
  // dm_control's randomize_limited_and_rotational_joints, in joint order
  for (int j = 0; j < model.njnt; ++j) {
    const int type = model.jnt_type[j];
    if (type != mjJNT_HINGE && type != mjJNT_SLIDE) continue;
    const int address = model.jnt_qposadr[j];
    if (model.jnt_limited[j]) {
      data.qpos[address] = rng.Uniform(model.jnt_range[2 * j], model.jnt_range[2 * j + 1]);
    } else if (type == mjJNT_HINGE) {
      data.qpos[address] = rng.Uniform(-kPi, kPi);
    }
  }
  return absl::OkStatus();
}

void WalkerEnv::BeforeStep(absl::Span<const double> action, mjData& data) const {
  for (size_t i = 0; i < action.size(); ++i) data.ctrl[i] = action[i];
}

void WalkerEnv::Observe(const mjModel& model, const mjData& data, absl::Span<double> out) const {
  out[0] = data.xpos[3 * bodies_[0] + 2];
  for (int i = 0; i < 7; ++i) {
    out[1 + 2 * i] = data.xmat[9 * bodies_[i] + 0];  // xx
    out[2 + 2 * i] = data.xmat[9 * bodies_[i] + 2];  // xz
  }
  for (int i = 0; i < 9; ++i) out[15 + i] = data.qvel[i];
}

double WalkerEnv::Reward(const mjModel& model, const mjData& data) const {
  const double height = data.xpos[3 * bodies_[0] + 2];
  const double upright = (1.0 + data.xmat[9 * bodies_[0] + 8]) / 2.0;
  const double standing = Tolerance(height, {1.2, kInf}, /*margin=*/0.6);
  const double stand = (3.0 * standing + upright) / 4.0;
  const double move = Tolerance(data.sensordata[com_velocity_address_], {1.0, kInf},
                                /*margin=*/0.5, Sigmoid::kLinear, /*value_at_margin=*/0.5);
  return stand * (5.0 * move + 1.0) / 6.0;
}

absl::StatusOr<std::unique_ptr<Env>> MakeWalker() {
  CTXRL_ASSIGN_OR_RETURN(std::string xml, ReadRunfile(WalkerEnv::kRunfile));
  CTXRL_ASSIGN_OR_RETURN(std::unique_ptr<WalkerEnv> env, WalkerEnv::Create(xml));
  return std::unique_ptr<Env>(std::move(env));
}

CTXRL_REGISTER_ENV("walker", [] { return MakeWalker(); });

}  // namespace ctxrl::envs::mujoco
