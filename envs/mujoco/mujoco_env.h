// File: envs/mujoco/mujoco_env.h
//
// The shared machinery of the MuJoCo environments (cartpole, ball_in_cup, walker), after
// dm_control's control.Environment: a task subclass says how a context becomes a compiled
// model, how an episode starts, how an action becomes controls, and what it observes and
// rewards; MujocoEnv does the rest of the Env contract.
//
// One control step (dm_control's "legacy step": what the task observes is computed from the
// state after the step, not the one before it):
//   ctrl <- task.BeforeStep(clip(action, -1, 1))
//   Euler:  mj_step2, (substeps - 1) x mj_step, mj_step1      (= substeps x mj_step of work;
//           everything of the position and velocity stages is current: body frames, tendon
//           lengths, velocity sensors, subtree velocities)
//   RK4:    substeps x mj_step, CheckStateIsFinite   (only qpos, qvel, act, ctrl and time are
//           current; derived quantities such as xmat are those of the last RK4 stage, so a task
//           on an RK4 model, i.e. cartpole, observes and rewards from the state itself; a
//           trailing mj_kinematics alone measured ~4% of a cartpole step)
//   CheckSimulatorHealth   (a new bad-state warning ends the episode with Internal)
//   reward <- task.Reward, observation <- task.Observe
// `substeps` = round(control_timestep / model timestep). Episodes never terminate: after
// spec().max_episode_steps steps the TimeStep is kLast with truncated = true, discount = 1.
//
// The model is MuJoCo's immutable half: SetContext compiles (or edits) the model for the new
// context at once, so context errors surface there, and Reset starts using it; an unchanged
// context reuses the model. The data (the state) is reset in place when the model did not
// change.
#ifndef CTXRL_ENVS_MUJOCO_MUJOCO_ENV_H_
#define CTXRL_ENVS_MUJOCO_MUJOCO_ENV_H_

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "base/rng.h"
#include "envs/env.h"
#include "envs/mujoco/model.h"

namespace ctxrl::envs::mujoco {

class MujocoEnv : public Env {
 public:
  MujocoEnv(const MujocoEnv&) = delete;
  MujocoEnv& operator=(const MujocoEnv&) = delete;

  const EnvSpec& spec() const override { return spec_; }
  // InvalidArgument (ValidateContext) for a bad key or value, or if the model for the context
  // does not compile; the previous context stays in force then.
  absl::Status SetContext(const Context& context) override;
  const Context& context() const override { return context_; }
  // Starts an episode under the current context; the initial state is drawn from Rng(seed).
  // Whatever error the task's initialisation returns (ball_in_cup: FailedPrecondition if no
  // collision-free start is found).
  absl::StatusOr<TimeStep> Reset(uint64_t seed) override;
  // InvalidArgument for a wrong-sized or non-finite action (finite values are clipped to
  // [-1, 1]); FailedPrecondition before Reset, after the kLast step or after an Internal
  // error; Internal if MuJoCo flagged a bad state (CheckSimulatorHealth), which ends the
  // episode.
  absl::StatusOr<TimeStep> Step(absl::Span<const double> action) override;

  // The compiled model and the state of the current (or last) episode, for physics checks and
  // diagnostics. REQUIRES: Reset has been called.
  const mjModel& model() const;
  const mjData& data() const;
  // The state, writable: a test can perturb it (inject a NaN, place a body) between steps.
  // Call mj_forward(&model(), &mutable_data()) after changing qpos / qvel, since the next Step
  // starts from the derived quantities of the last one. REQUIRES: Reset has been called.
  mjData& mutable_data();

  // The model the next Reset will use (the current context's). Never null after Create.
  const mjModel& context_model() const { return *context_model_; }

  double control_timestep() const { return control_timestep_; }  // s per Step
  // MuJoCo steps per Step for the current context's model.
  int substeps() const { return context_substeps_; }

 protected:
  // `spec` has the task's action dimension with bounds [-1, 1] and its context parameters;
  // `control_timestep` is in seconds. Call Initialize() before use.
  MujocoEnv(EnvSpec spec, double control_timestep);

  // Compiles the default context's model. The factories call it; an error means the task's
  // MJCF does not load.
  absl::Status Initialize();

  // --- the task -----------------------------------------------------------------------------
  // The model for `context` (complete and validated: every parameter of spec(), in spec order).
  // InvalidArgument if it does not compile.
  virtual absl::StatusOr<MjModelPtr> BuildModel(const Context& context) const = 0;
  // Sets the initial state in `data`, which has just been reset (mj_resetData); MujocoEnv
  // calls mj_forward afterwards. `context` as for BuildModel.
  virtual absl::Status InitializeEpisode(const mjModel& model, const Context& context, Rng& rng,
                                         mjData& data) const = 0;
  // Writes data.ctrl for `action` [spec().action.dim], already clipped to [-1, 1].
  virtual void BeforeStep(absl::Span<const double> action, mjData& data) const = 0;
  // Called by Reset with the episode's context, before InitializeEpisode, for task parameters
  // that are not part of the model (cartpole's action factor).
  virtual void SetEpisodeContext(const Context& context) {}
  // The observation [spec().observation.dim] of the current state.
  virtual void Observe(const mjModel& model, const mjData& data, absl::Span<double> out) const = 0;
  // The reward of the current state (after the step's physics; may read data.ctrl).
  virtual double Reward(const mjModel& model, const mjData& data) const = 0;

 private:
  TimeStep MakeTimeStep(StepType type, double reward) const;
  // round(control_timestep / timestep); CTXRL_CHECKs that it divides evenly.
  int SubstepsFor(const mjModel& model) const;

  EnvSpec spec_;
  double control_timestep_;
  Context context_;                               // complete; used from the next Reset on
  std::shared_ptr<const mjModel> context_model_;  // compiled for context_
  int context_substeps_ = 0;

  // the running (or last) episode
  std::shared_ptr<const mjModel> model_;
  MjDataPtr data_;
  int substeps_ = 0;
  WarningCounts warnings_;
  std::vector<double> action_;  // [action.dim], clipped
  int steps_ = 0;
  bool running_ = false;  // between Reset and the kLast step or an error
  bool failed_ = false;   // the episode ended with an Internal error
};

}  // namespace ctxrl::envs::mujoco

#endif  // CTXRL_ENVS_MUJOCO_MUJOCO_ENV_H_
