#include "envs/mujoco/planar_runner.h"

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

namespace ctxrl::envs::mujoco {
namespace {

constexpr int kGravity = 0;  // indices into the complete context (spec order)
constexpr int kActuatorStrength = 1;
constexpr double kInf = std::numeric_limits<double>::infinity();

EnvSpec MakeSpec(const PlanarRunnerBody& body) {
  const int joints = body.num_hinges + 3;
  const int positions = joints - 1;  // without rootx
  const int dim = positions + joints;
  EnvSpec spec;
  spec.name = body.name;
  spec.observation = {dim, std::vector<double>(dim, -kInf), std::vector<double>(dim, kInf)};
  // the velocities are clipped
  for (int i = positions; i < dim; ++i) {
    spec.observation.minimum[i] = -PlanarRunnerEnv::kVelocityClip;
    spec.observation.maximum[i] = PlanarRunnerEnv::kVelocityClip;
  }
  spec.action = {body.num_hinges, std::vector<double>(body.num_hinges, -1.0),
                 std::vector<double>(body.num_hinges, 1.0)};
  spec.max_episode_steps = PlanarRunnerEnv::kMaxEpisodeSteps;
  spec.context_parameters = {
      ContextParameter{"gravity", 9.81, 0.0, kInf, false, {}},
      ContextParameter{"actuator_strength", 1.0, 0.0, kInf, /*min_exclusive=*/true, {}},
  };
  return spec;
}

}  // namespace

PlanarRunnerEnv::PlanarRunnerEnv(PlanarRunnerBody body, MjModelPtr base)
    : MujocoEnv(MakeSpec(body), kControlTimestep),
      body_(std::move(body)),
      num_joints_(body_.num_hinges + 3),
      base_(std::move(base)) {}

absl::StatusOr<std::unique_ptr<PlanarRunnerEnv>> PlanarRunnerEnv::Create(PlanarRunnerBody body,
                                                                         const std::string& xml) {
  CTXRL_CHECK(body.num_hinges > 0 && body.is_healthy != nullptr)
      << body.name << ": a runner needs hinges (has " << body.num_hinges << ") and a healthy test";
  CTXRL_ASSIGN_OR_RETURN(MjModelPtr base, LoadModelFromString(xml));
  // Observe, Reward and the healthy tests index qpos / qvel directly: rootx, rootz, rooty, then
  // the hinges
  const int joints = body.num_hinges + 3;
  bool layout = base->nq == joints && base->nv == joints && base->njnt == joints &&
                base->nu == body.num_hinges;
  const char* roots[3] = {"rootx", "rootz", "rooty"};
  for (int j = 0; layout && j < 3; ++j) {
    layout = mj_name2id(base.get(), mjOBJ_JOINT, roots[j]) == j && base->jnt_qposadr[j] == j;
  }
  if (!layout) {
    return absl::InvalidArgumentError(absl::StrCat(
        body.name, " MJCF must have ", joints, " single-dof joints, rootx, rootz and rooty first, and ",
        body.num_hinges, " actuators; has nq ", base->nq, ", nv ", base->nv, ", ", base->nu,
        " actuators"));
  }
  std::unique_ptr<PlanarRunnerEnv> env(new PlanarRunnerEnv(std::move(body), std::move(base)));
  CTXRL_RETURN_IF_ERROR(env->Initialize());
  return env;
}

absl::StatusOr<MjModelPtr> PlanarRunnerEnv::BuildModel(const Context& context) const {
  // gravity and gear enter the dynamics directly: an edited copy of the compiled model
  return WithGravityAndGearScale(*base_, context.values[kGravity].second,
                                 context.values[kActuatorStrength].second);
}

bool PlanarRunnerEnv::IsHealthy() const { return IsHealthy(data()); }

bool PlanarRunnerEnv::IsHealthy(const mjData& data) const {
  return body_.is_healthy(absl::MakeConstSpan(data.qpos, num_joints_),
                          absl::MakeConstSpan(data.qvel, num_joints_));
}

absl::Status PlanarRunnerEnv::InitializeEpisode(const mjModel& model, const Context& context,
                                                Rng& rng, mjData& data) const {
  // Gymnasium's reset_model: one draw for all of qpos, then one for all of qvel
  for (int i = 0; i < model.nq; ++i) {
    data.qpos[i] = model.qpos0[i] + rng.Uniform(-kResetNoise, kResetNoise);
  }
  for (int i = 0; i < model.nv; ++i) data.qvel[i] = rng.Uniform(-kResetNoise, kResetNoise);
  return absl::OkStatus();
}

void PlanarRunnerEnv::BeforeStep(absl::Span<const double> action, mjData& data) const {
  x_before_ = data.qpos[0];
  for (int i = 0; i < body_.num_hinges; ++i) data.ctrl[i] = action[i];
}

void PlanarRunnerEnv::Observe(const mjModel& model, const mjData& data,
                              absl::Span<double> out) const {
  const int positions = num_joints_ - 1;
  for (int i = 0; i < positions; ++i) out[i] = data.qpos[1 + i];  // without rootx
  for (int i = 0; i < num_joints_; ++i) {
    out[positions + i] = std::clamp(data.qvel[i], -kVelocityClip, kVelocityClip);
  }
}

double PlanarRunnerEnv::Reward(const mjModel& model, const mjData& data) const {
  // RK4 leaves qpos, qvel and ctrl current (mujoco_env.h)
  const double forward = (data.qpos[0] - x_before_) / kControlTimestep;
  const double healthy = IsHealthy(data) ? kHealthyReward : 0.0;
  double control = 0.0;
  for (int i = 0; i < body_.num_hinges; ++i) control += data.ctrl[i] * data.ctrl[i];
  return forward + healthy - kControlCostWeight * control;
}

absl::StatusOr<std::unique_ptr<PlanarRunnerEnv>> MakePlanarRunner(const PlanarRunnerBody& body,
                                                                  const std::string& runfile) {
  CTXRL_ASSIGN_OR_RETURN(std::string xml, ReadRunfile(runfile));
  return PlanarRunnerEnv::Create(body, xml);
}

}  // namespace ctxrl::envs::mujoco
