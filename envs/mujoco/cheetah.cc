#include "envs/mujoco/cheetah.h"

#include <mujoco/mujoco.h>

#include <array>
#include <cstddef>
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
#include "envs/mujoco/internal/mjcf_edit.h"
#include "envs/mujoco/model.h"
#include "envs/mujoco/mujoco_env.h"
#include "envs/mujoco/tolerance.h"
#include "envs/registry.h"

namespace ctxrl::envs::mujoco {
namespace {

constexpr int kLength = 0;  // indices into the complete context (spec order)
constexpr int kActionFactor = 1;
constexpr double kInf = std::numeric_limits<double>::infinity();
// the bodies whose pos the length scales: kLegs[1], [2], [4], [5] (not the thighs: the hips stay)
constexpr int kScaledBodies[4] = {1, 2, 4, 5};

EnvSpec MakeSpec() {
  EnvSpec spec;
  spec.name = "cheetah_run";
  spec.observation = {17, std::vector<double>(17, -kInf), std::vector<double>(17, kInf)};
  spec.action = {6, std::vector<double>(6, -1.0), std::vector<double>(6, 1.0)};
  spec.max_episode_steps = CheetahEnv::kMaxEpisodeSteps;
  spec.context_parameters = {
      ContextParameter{"length", 1.0, CheetahEnv::kMinLength, CheetahEnv::kMaxLength, false, {}},
      ContextParameter{"action_factor", 1.0, -1.0, 1.0, false, {-1.0, 1.0}},
  };
  return spec;
}

// a position in the x-z plane scaled by `length` (y, across the plane, unchanged)
std::string ScaledPos(const std::array<double, 3>& pos, double length) {
  return internal::MjcfNumbers({length * pos[0], pos[1], length * pos[2]});
}

}  // namespace

CheetahEnv::CheetahEnv(std::string xml)
    : MujocoEnv(MakeSpec(), kControlTimestep), xml_(std::move(xml)) {}

absl::StatusOr<std::unique_ptr<CheetahEnv>> CheetahEnv::Create(std::string xml) {
  std::unique_ptr<CheetahEnv> env(new CheetahEnv(std::move(xml)));
  for (int i = 0; i < 6; ++i) {
    CTXRL_ASSIGN_OR_RETURN(env->geom_pos_[i],
                           internal::GetMjcfArray<3>(env->xml_, "geom", kLegs[i], "pos"));
    CTXRL_ASSIGN_OR_RETURN(env->geom_size_[i],
                           internal::GetMjcfArray<2>(env->xml_, "geom", kLegs[i], "size"));
  }
  for (int i = 0; i < 4; ++i) {
    CTXRL_ASSIGN_OR_RETURN(
        env->body_pos_[i],
        internal::GetMjcfArray<3>(env->xml_, "body", kLegs[kScaledBodies[i]], "pos"));
  }
  CTXRL_RETURN_IF_ERROR(env->Initialize());
  const mjModel& m = env->context_model();
  const int sensor = mj_name2id(&m, mjOBJ_SENSOR, "torso_subtreelinvel");
  // Observe and InitializeEpisode index qpos / qvel / ctrl directly: every joint has one dof,
  // the leg hinges come after the three root joints, in kLegs order, as do the motors
  bool layout = sensor >= 0 && m.nq == 9 && m.nv == 9 && m.njnt == 9 && m.nu == 6;
  for (int i = 0; layout && i < 6; ++i) {
    const int joint = mj_name2id(&m, mjOBJ_JOINT, kLegs[i]);
    layout = joint == 3 + i && m.jnt_limited[joint] && m.jnt_qposadr[joint] == joint &&
             mj_name2id(&m, mjOBJ_ACTUATOR, kLegs[i]) == i && m.actuator_trnid[2 * i] == joint;
  }
  for (int j = 0; layout && j < 3; ++j) layout = !m.jnt_limited[j] && m.jnt_qposadr[j] == j;
  if (!layout) {
    return absl::InvalidArgumentError(
        "cheetah MJCF must have the sensor 'torso_subtreelinvel', 3 unlimited root joints, then "
        "the limited hinges bthigh, bshin, bfoot, fthigh, fshin, ffoot and a motor on each, in "
        "that order");
  }
  env->com_velocity_address_ = m.sensor_adr[sensor];
  return env;
}

absl::StatusOr<MjModelPtr> CheetahEnv::BuildModel(const Context& context) const {
  const double length = context.values[kLength].second;
  // the legs' geometry changes: regenerate the MJCF so the compiler re-derives masses and
  // inertias, and rescales them to the total mass (as the reference recompiles its edited XML)
  std::string xml = xml_;
  for (int i = 0; i < 6; ++i) {
    CTXRL_ASSIGN_OR_RETURN(xml, internal::SetMjcfAttribute(xml, "geom", kLegs[i], "pos",
                                                           ScaledPos(geom_pos_[i], length)));
    CTXRL_ASSIGN_OR_RETURN(
        xml, internal::SetMjcfAttribute(
                 xml, "geom", kLegs[i], "size",
                 internal::MjcfNumbers({geom_size_[i][0], length * geom_size_[i][1]})));
  }
  for (int i = 0; i < 4; ++i) {
    CTXRL_ASSIGN_OR_RETURN(xml, internal::SetMjcfAttribute(xml, "body", kLegs[kScaledBodies[i]],
                                                           "pos", ScaledPos(body_pos_[i], length)));
  }
  absl::StatusOr<MjModelPtr> model = LoadModelFromString(xml);
  if (!model.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("context ", Context{{{"length", length}}}.ToString(), " for ", spec().name,
                     " gives a model that does not compile: ", model.status().message()));
  }
  return model;
}

void CheetahEnv::SetEpisodeContext(const Context& context) {
  action_factor_ = context.values[kActionFactor].second;
}

absl::Status CheetahEnv::InitializeEpisode(const mjModel& model, const Context& context, Rng& rng,
                                           mjData& data) const {
  // dm_control resets into its reset context with a forward pass at the reference pose (zero
  // control) and only then draws the pose, so the first settling step below integrates from the
  // derived quantities (mass matrix, contacts, forces) of the reference pose, not the drawn one
  mj_forward(&model, &data);
  for (int j = 0; j < model.njnt; ++j) {
    if (!model.jnt_limited[j]) continue;
    data.qpos[model.jnt_qposadr[j]] =
        rng.Uniform(model.jnt_range[2 * j], model.jnt_range[2 * j + 1]);
  }
  // settle: dm_control's physics.step(nstep=200) with its Euler "legacy step"
  WarningCounts seen = WarningCounts::Of(data);
  mj_step2(&model, &data);
  for (int i = 1; i < kSettleSteps; ++i) mj_step(&model, &data);
  mj_step1(&model, &data);
  if (absl::Status health = CheckSimulatorHealth(data, seen); !health.ok()) {
    return absl::InternalError(absl::StrCat(spec().name, " under ", context.ToString(),
                                            ": the simulation failed while the cheetah settled at "
                                            "reset: ",
                                            health.message()));
  }
  data.time = 0.0;
  return absl::OkStatus();
}

void CheetahEnv::BeforeStep(absl::Span<const double> action, mjData& data) const {
  for (size_t i = 0; i < 6; ++i) data.ctrl[i] = action_factor_ * action[i];
}

void CheetahEnv::Observe(const mjModel& model, const mjData& data, absl::Span<double> out) const {
  for (int i = 0; i < 8; ++i) out[i] = data.qpos[1 + i];  // without rootx
  for (int i = 0; i < 9; ++i) out[8 + i] = data.qvel[i];
}

double CheetahEnv::Reward(const mjModel& model, const mjData& data) const {
  // the sensor is current: the Euler step ends with mj_step1 (mujoco_env.h)
  return Tolerance(data.sensordata[com_velocity_address_], {kRunSpeed, kInf},
                   /*margin=*/kRunSpeed, Sigmoid::kLinear, /*value_at_margin=*/0.0);
}

absl::StatusOr<std::unique_ptr<Env>> MakeCheetahRun() {
  CTXRL_ASSIGN_OR_RETURN(std::string xml, ReadRunfile(CheetahEnv::kRunfile));
  CTXRL_ASSIGN_OR_RETURN(std::unique_ptr<CheetahEnv> env, CheetahEnv::Create(std::move(xml)));
  return std::unique_ptr<Env>(std::move(env));
}

CTXRL_REGISTER_ENV("cheetah_run", [] { return MakeCheetahRun(); });

}  // namespace ctxrl::envs::mujoco
