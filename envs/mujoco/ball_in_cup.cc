#include "envs/mujoco/ball_in_cup.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "base/check.h"
#include "base/rng.h"
#include "base/status_macros.h"
#include "envs/env.h"
#include "envs/mujoco/internal/mjcf_edit.h"
#include "envs/mujoco/model.h"
#include "envs/mujoco/mujoco_env.h"
#include "envs/registry.h"

namespace ctxrl::envs::mujoco {
namespace {

constexpr int kGravity = 0;  // indices into the complete context (spec order)
constexpr int kDistance = 1;
constexpr double kDefaultDistance = 0.3;  // m, the string length of the MJCF

EnvSpec MakeSpec() {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  EnvSpec spec;
  spec.name = "ball_in_cup";
  spec.observation = {8, std::vector<double>(8, -kInf), std::vector<double>(8, kInf)};
  spec.action = {2, {-1.0, -1.0}, {1.0, 1.0}};
  spec.max_episode_steps = BallInCupEnv::kMaxEpisodeSteps;
  spec.context_parameters = {
      ContextParameter{"gravity", 9.81, 0.0, kInf, false, {}},
      ContextParameter{"distance", kDefaultDistance, 0.05, 0.9, false, {}},
  };
  return spec;
}

// "x y z" -> the three numbers.
absl::StatusOr<std::vector<double>> ParseVector3(const std::string& text) {
  std::vector<double> values;
  for (absl::string_view part : absl::StrSplit(text, ' ', absl::SkipWhitespace())) {
    double v = 0;
    if (!absl::SimpleAtod(part, &v)) break;
    values.push_back(v);
  }
  if (values.size() != 3) {
    return absl::InvalidArgumentError(absl::StrCat("expected 3 numbers, got '", text, "'"));
  }
  return values;
}

}  // namespace

BallInCupEnv::BallInCupEnv(std::string xml)
    : MujocoEnv(MakeSpec(), kControlTimestep), xml_(std::move(xml)) {}

absl::StatusOr<std::unique_ptr<BallInCupEnv>> BallInCupEnv::Create(std::string xml) {
  std::unique_ptr<BallInCupEnv> env(new BallInCupEnv(std::move(xml)));
  CTXRL_ASSIGN_OR_RETURN(std::string pos,
                         internal::GetMjcfAttribute(env->xml_, "body", "ball", "pos"));
  CTXRL_ASSIGN_OR_RETURN(std::vector<double> ball_pos, ParseVector3(pos));
  env->ball_body_z_ = ball_pos[2];
  CTXRL_RETURN_IF_ERROR(env->Initialize());
  const mjModel& m = env->context_model();
  env->ball_body_ = mj_name2id(&m, mjOBJ_BODY, "ball");
  env->ball_geom_ = mj_name2id(&m, mjOBJ_GEOM, "ball");
  env->target_site_ = mj_name2id(&m, mjOBJ_SITE, "target");
  if (env->ball_body_ < 0 || env->ball_geom_ < 0 || env->target_site_ < 0 || m.nq != 4 ||
      m.nu != 2 || m.ntendon != 1) {
    return absl::InvalidArgumentError(
        "ball_in_cup MJCF must have a body and geom 'ball', a site 'target', 4 joints, 2 "
        "actuators and 1 tendon");
  }
  return env;
}

absl::StatusOr<MjModelPtr> BallInCupEnv::BuildModel(const Context& context) const {
  const double distance = context.values[kDistance].second;
  // the string length moves the ball's body: recompile so every derived quantity follows
  CTXRL_ASSIGN_OR_RETURN(std::string xml,
                         internal::SetMjcfAttribute(xml_, "spatial", "string", "range",
                                                    internal::MjcfNumbers({0, distance})));
  CTXRL_ASSIGN_OR_RETURN(
      xml, internal::SetMjcfAttribute(
               xml, "body", "ball", "pos",
               internal::MjcfNumbers({0, 0, ball_body_z_ + (kDefaultDistance - distance)})));
  CTXRL_ASSIGN_OR_RETURN(MjModelPtr model, LoadModelFromString(xml));
  model->opt.gravity[0] = 0.0;
  model->opt.gravity[1] = 0.0;
  model->opt.gravity[2] = -context.values[kGravity].second;
  return model;
}

absl::Status BallInCupEnv::InitializeEpisode(const mjModel& model, const Context& context, Rng& rng,
                                             mjData& data) const {
  // a collision-free random ball position (qpos 2, 3: ball_x, ball_z)
  for (int draw = 0; draw < kMaxInitialDraws; ++draw) {
    data.qpos[2] = rng.Uniform(-0.2, 0.2);
    data.qpos[3] = rng.Uniform(0.2, 0.5);
    mj_forward(&model, &data);
    if (data.ncon == 0) return absl::OkStatus();
  }
  return absl::FailedPreconditionError(
      absl::StrCat("ball_in_cup: no collision-free initial ball position in ", kMaxInitialDraws,
                   " draws under context ", context.ToString()));
}

void BallInCupEnv::BeforeStep(absl::Span<const double> action, mjData& data) const {
  data.ctrl[0] = action[0];
  data.ctrl[1] = action[1];
}

void BallInCupEnv::Observe(const mjModel& model, const mjData& data, absl::Span<double> out) const {
  for (int i = 0; i < 4; ++i) out[i] = data.qpos[i];
  for (int i = 0; i < 4; ++i) out[4 + i] = data.qvel[i];
}

double BallInCupEnv::Reward(const mjModel& model, const mjData& data) const {
  const double ball_radius = model.geom_size[3 * ball_geom_];
  for (int axis : {0, 2}) {  // x and z
    const double offset =
        data.site_xpos[3 * target_site_ + axis] - data.xpos[3 * ball_body_ + axis];
    if (!(std::abs(offset) < model.site_size[3 * target_site_ + axis] - ball_radius)) return 0.0;
  }
  return 1.0;
}

absl::StatusOr<std::unique_ptr<Env>> MakeBallInCup() {
  CTXRL_ASSIGN_OR_RETURN(std::string xml, ReadRunfile(BallInCupEnv::kRunfile));
  CTXRL_ASSIGN_OR_RETURN(std::unique_ptr<BallInCupEnv> env, BallInCupEnv::Create(std::move(xml)));
  return std::unique_ptr<Env>(std::move(env));
}

CTXRL_REGISTER_ENV("ball_in_cup", [] { return MakeBallInCup(); });

}  // namespace ctxrl::envs::mujoco
