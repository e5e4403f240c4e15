#include "envs/mujoco/mujoco_env.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <memory>
#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "base/check.h"
#include "base/rng.h"
#include "base/status_macros.h"
#include "envs/env.h"
#include "envs/mujoco/model.h"

namespace ctxrl::envs::mujoco {

MujocoEnv::MujocoEnv(EnvSpec spec, double control_timestep)
    : spec_(std::move(spec)), control_timestep_(control_timestep) {
  CTXRL_CHECK_GT(control_timestep_, 0.0) << spec_.name;
  action_.resize(static_cast<size_t>(spec_.action.dim));
}

absl::Status MujocoEnv::Initialize() {
  CTXRL_ASSIGN_OR_RETURN(Context defaults, CompleteContext(spec_, Context{}));
  CTXRL_ASSIGN_OR_RETURN(MjModelPtr model, BuildModel(defaults));
  context_substeps_ = SubstepsFor(*model);
  context_model_ = std::shared_ptr<const mjModel>(model.release(), MjModelDeleter());
  context_ = std::move(defaults);
  return absl::OkStatus();
}

int MujocoEnv::SubstepsFor(const mjModel& model) const {
  const double ratio = control_timestep_ / model.opt.timestep;
  const int substeps = static_cast<int>(std::lround(ratio));
  CTXRL_CHECK(substeps >= 1 && std::abs(ratio - substeps) < 1e-6)
      << spec_.name << ": control timestep " << control_timestep_
      << " s is not a whole number of model timesteps " << model.opt.timestep << " s";
  return substeps;
}

absl::Status MujocoEnv::SetContext(const Context& context) {
  CTXRL_ASSIGN_OR_RETURN(Context complete, CompleteContext(spec_, context));
  if (context_model_ != nullptr && complete.values == context_.values) return absl::OkStatus();
  CTXRL_ASSIGN_OR_RETURN(MjModelPtr model, BuildModel(complete));
  context_substeps_ = SubstepsFor(*model);
  context_model_ = std::shared_ptr<const mjModel>(model.release(), MjModelDeleter());
  context_ = std::move(complete);
  return absl::OkStatus();
}

absl::StatusOr<TimeStep> MujocoEnv::Reset(uint64_t seed) {
  CTXRL_CHECK(context_model_ != nullptr) << spec_.name << ": Initialize() was not called";
  running_ = false;
  failed_ = false;
  if (model_ != context_model_ || data_ == nullptr) {
    model_ = context_model_;
    data_ = MakeData(*model_);
  } else {
    mj_resetData(model_.get(), data_.get());
  }
  substeps_ = context_substeps_;
  SetEpisodeContext(context_);

  Rng rng(seed);
  CTXRL_RETURN_IF_ERROR(InitializeEpisode(*model_, context_, rng, *data_));
  mj_forward(model_.get(), data_.get());
  warnings_ = WarningCounts::Of(*data_);
  steps_ = 0;
  running_ = true;
  return MakeTimeStep(StepType::kFirst, 0.0);
}

absl::StatusOr<TimeStep> MujocoEnv::Step(absl::Span<const double> action) {
  if (!running_) {
    const char* why = model_ == nullptr ? "before Reset"
                      : failed_         ? "after the simulation failed"
                                        : "after the last step";
    return absl::FailedPreconditionError(
        absl::StrCat(spec_.name, ": Step called ", why, "; call Reset first"));
  }
  CTXRL_RETURN_IF_ERROR(ValidateAction(spec_, action));
  ClipToBounds(spec_.action, action, absl::MakeSpan(action_));
  BeforeStep(action_, *data_);

  const mjModel* m = model_.get();
  mjData* d = data_.get();
  absl::Status health;
  if (m->opt.integrator == mjINT_RK4) {
    // RK4 cannot be split into step1/step2; check the final state ourselves (mj_step checks
    // it only at the start of the next step)
    for (int i = 0; i < substeps_; ++i) mj_step(m, d);
    health = CheckSimulatorHealth(*d, warnings_);
    if (health.ok()) health = CheckStateIsFinite(*m, *d);
  } else {
    // the previous mj_step1 (or Reset's mj_forward) already did this state's position stage
    mj_step2(m, d);
    for (int i = 1; i < substeps_; ++i) mj_step(m, d);
    mj_step1(m, d);  // positions/velocities-dependent quantities for the task
    health = CheckSimulatorHealth(*d, warnings_);
  }
  if (!health.ok()) {
    running_ = false;
    failed_ = true;
    return absl::Status(health.code(),
                        absl::StrCat(spec_.name, " at step ", steps_ + 1, ": ", health.message()));
  }

  const double reward = Reward(*m, *d);
  ++steps_;
  if (steps_ >= spec_.max_episode_steps) {
    running_ = false;
    TimeStep last = MakeTimeStep(StepType::kLast, reward);
    last.truncated = true;
    return last;
  }
  return MakeTimeStep(StepType::kMid, reward);
}

TimeStep MujocoEnv::MakeTimeStep(StepType type, double reward) const {
  TimeStep timestep;
  timestep.type = type;
  timestep.reward = reward;
  timestep.discount = 1.0;
  timestep.observation.resize(static_cast<size_t>(spec_.observation.dim));
  Observe(*model_, *data_, absl::MakeSpan(timestep.observation));
  return timestep;
}

const mjModel& MujocoEnv::model() const {
  CTXRL_CHECK(model_ != nullptr) << spec_.name << ": model() before Reset";
  return *model_;
}

const mjData& MujocoEnv::data() const {
  CTXRL_CHECK(data_ != nullptr) << spec_.name << ": data() before Reset";
  return *data_;
}

mjData& MujocoEnv::mutable_data() {
  CTXRL_CHECK(data_ != nullptr) << spec_.name << ": mutable_data() before Reset";
  return *data_;
}

}  // namespace ctxrl::envs::mujoco
