#include "envs/mujoco/reacher.h"

#include <mujoco/mujoco.h>

#include <array>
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
#include "envs/mujoco/internal/mjcf_edit.h"
#include "envs/mujoco/model.h"
#include "envs/mujoco/mujoco_env.h"
#include "envs/mujoco/tolerance.h"
#include "envs/registry.h"

namespace ctxrl::envs::mujoco {
namespace {

constexpr int kLength = 0;  // indices into the complete context (spec order)
constexpr int kActionFactor = 1;
constexpr double kPi = 3.14159265358979323846;

EnvSpec MakeSpec(ReacherVariant variant) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  EnvSpec spec;
  spec.name = ReacherVariantName(variant);
  spec.observation = {6, std::vector<double>(6, -kInf), std::vector<double>(6, kInf)};
  spec.action = {2, {-1.0, -1.0}, {1.0, 1.0}};
  spec.max_episode_steps = ReacherEnv::kMaxEpisodeSteps;
  spec.context_parameters = {
      ContextParameter{"length", 1.0, ReacherEnv::kMinLength, ReacherEnv::kMaxLength, false, {}},
      ContextParameter{"action_factor", 1.0, -1.0, 1.0, false, {-1.0, 1.0}},
  };
  return spec;
}

// `a` with its x (index 3 of a fromto, 0 of a pos) multiplied by `length`.
std::string ScaledFromto(const std::array<double, 6>& a, double length) {
  return internal::MjcfNumbers({a[0], a[1], a[2], length * a[3], a[4], a[5]});
}
std::string ScaledPos(const std::array<double, 3>& a, double length) {
  return internal::MjcfNumbers({length * a[0], a[1], a[2]});
}

}  // namespace

const char* ReacherVariantName(ReacherVariant variant) {
  return variant == ReacherVariant::kEasy ? "reacher_easy" : "reacher_hard";
}

double ReacherTargetRadius(ReacherVariant variant) {
  return variant == ReacherVariant::kEasy ? 0.05 : 0.015;
}

ReacherEnv::ReacherEnv(std::string xml, ReacherVariant variant)
    : MujocoEnv(MakeSpec(variant), kControlTimestep),
      xml_(std::move(xml)),
      target_radius_(ReacherTargetRadius(variant)) {}

absl::StatusOr<std::unique_ptr<ReacherEnv>> ReacherEnv::Create(std::string xml,
                                                               ReacherVariant variant) {
  std::unique_ptr<ReacherEnv> env(new ReacherEnv(std::move(xml), variant));
  CTXRL_ASSIGN_OR_RETURN(env->arm_fromto_,
                         internal::GetMjcfArray<6>(env->xml_, "geom", "arm", "fromto"));
  CTXRL_ASSIGN_OR_RETURN(env->hand_fromto_,
                         internal::GetMjcfArray<6>(env->xml_, "geom", "hand", "fromto"));
  CTXRL_ASSIGN_OR_RETURN(env->hand_pos_,
                         internal::GetMjcfArray<3>(env->xml_, "body", "hand", "pos"));
  CTXRL_ASSIGN_OR_RETURN(env->finger_pos_,
                         internal::GetMjcfArray<3>(env->xml_, "body", "finger", "pos"));
  CTXRL_RETURN_IF_ERROR(env->Initialize());
  const mjModel& m = env->context_model();
  env->finger_geom_ = mj_name2id(&m, mjOBJ_GEOM, "finger");
  env->target_geom_ = mj_name2id(&m, mjOBJ_GEOM, "target");
  const int target_body = mj_name2id(&m, mjOBJ_BODY, "target");
  if (env->finger_geom_ < 0 || env->target_geom_ < 0 || target_body < 0 ||
      m.body_mocapid[target_body] < 0 || m.geom_bodyid[env->target_geom_] != target_body ||
      m.nq != 2 || m.nv != 2 || m.nu != 2) {
    return absl::InvalidArgumentError(
        "reacher MJCF must have a geom 'finger', a mocap body 'target' holding the geom "
        "'target', 2 hinge joints (shoulder, wrist) and 2 actuators");
  }
  env->target_mocap_ = m.body_mocapid[target_body];
  return env;
}

absl::StatusOr<MjModelPtr> ReacherEnv::BuildModel(const Context& context) const {
  const double length = context.values[kLength].second;
  // the links' geometry changes: regenerate the MJCF so the compiler re-derives masses and
  // inertias (as the reference recompiles its edited XML)
  CTXRL_ASSIGN_OR_RETURN(std::string xml,
                         internal::SetMjcfAttribute(xml_, "geom", "target", "size",
                                                    internal::MjcfNumbers({target_radius_})));
  CTXRL_ASSIGN_OR_RETURN(xml, internal::SetMjcfAttribute(xml, "geom", "arm", "fromto",
                                                         ScaledFromto(arm_fromto_, length)));
  CTXRL_ASSIGN_OR_RETURN(
      xml, internal::SetMjcfAttribute(xml, "body", "hand", "pos", ScaledPos(hand_pos_, length)));
  CTXRL_ASSIGN_OR_RETURN(xml, internal::SetMjcfAttribute(xml, "geom", "hand", "fromto",
                                                         ScaledFromto(hand_fromto_, length)));
  CTXRL_ASSIGN_OR_RETURN(xml, internal::SetMjcfAttribute(xml, "body", "finger", "pos",
                                                         ScaledPos(finger_pos_, length)));
  absl::StatusOr<MjModelPtr> model = LoadModelFromString(xml);
  if (!model.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("context ", Context{{{"length", length}}}.ToString(), " for ", spec().name,
                     " gives a model that does not compile: ", model.status().message()));
  }
  return model;
}

void ReacherEnv::SetEpisodeContext(const Context& context) {
  action_factor_ = context.values[kActionFactor].second;
}

absl::Status ReacherEnv::InitializeEpisode(const mjModel& model, const Context& context, Rng& rng,
                                           mjData& data) const {
  // dm_control's randomize_limited_and_rotational_joints, in joint order: the unlimited
  // shoulder over a full turn, the wrist over its range
  for (int j = 0; j < model.njnt; ++j) {
    const int address = model.jnt_qposadr[j];
    data.qpos[address] = model.jnt_limited[j]
                             ? rng.Uniform(model.jnt_range[2 * j], model.jnt_range[2 * j + 1])
                             : rng.Uniform(-kPi, kPi);
  }
  // the target, drawn after the joints as upstream; its height stays the body's (0.01 m)
  const double angle = rng.Uniform(0.0, 2.0 * kPi);
  const double radius = rng.Uniform(0.05, 0.20);
  data.mocap_pos[3 * target_mocap_ + 0] = radius * std::sin(angle);
  data.mocap_pos[3 * target_mocap_ + 1] = radius * std::cos(angle);
  return absl::OkStatus();
}

void ReacherEnv::BeforeStep(absl::Span<const double> action, mjData& data) const {
  data.ctrl[0] = action_factor_ * action[0];
  data.ctrl[1] = action_factor_ * action[1];
}

void ReacherEnv::Observe(const mjModel& model, const mjData& data, absl::Span<double> out) const {
  out[0] = data.qpos[0];
  out[1] = data.qpos[1];
  // geom_xpos is current: the Euler step ends with mj_step1 (mujoco_env.h)
  out[2] = data.geom_xpos[3 * target_geom_ + 0] - data.geom_xpos[3 * finger_geom_ + 0];
  out[3] = data.geom_xpos[3 * target_geom_ + 1] - data.geom_xpos[3 * finger_geom_ + 1];
  out[4] = data.qvel[0];
  out[5] = data.qvel[1];
}

double ReacherEnv::Reward(const mjModel& model, const mjData& data) const {
  const double dx = data.geom_xpos[3 * target_geom_ + 0] - data.geom_xpos[3 * finger_geom_ + 0];
  const double dy = data.geom_xpos[3 * target_geom_ + 1] - data.geom_xpos[3 * finger_geom_ + 1];
  const double radii = model.geom_size[3 * target_geom_] + model.geom_size[3 * finger_geom_];
  return Tolerance(std::sqrt(dx * dx + dy * dy), {0.0, radii});
}

absl::StatusOr<std::unique_ptr<Env>> MakeReacher(ReacherVariant variant) {
  CTXRL_ASSIGN_OR_RETURN(std::string xml, ReadRunfile(ReacherEnv::kRunfile));
  CTXRL_ASSIGN_OR_RETURN(std::unique_ptr<ReacherEnv> env,
                         ReacherEnv::Create(std::move(xml), variant));
  return std::unique_ptr<Env>(std::move(env));
}

CTXRL_REGISTER_ENV("reacher_easy", [] { return MakeReacher(ReacherVariant::kEasy); });
CTXRL_REGISTER_ENV("reacher_hard", [] { return MakeReacher(ReacherVariant::kHard); });

}  // namespace ctxrl::envs::mujoco
