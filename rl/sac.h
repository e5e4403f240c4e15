// File: rl/sac.h
//
// Soft Actor-Critic (Haarnoja et al. 2018) as CleanRL's sac_continuous_action.py
// (docs/methods.md, "SAC"), for the contextual setting: a ContextMethod (rl/context_method.h)
// conditions every network with features f appended to its input and/or the weights of an
// adapter after its trunk (DR: neither). What the losses compute is in rl/sac_losses.h; this
// learner owns the networks, the optimizers and the order of the steps.
//
// Networks (nn/adapted_mlp.h; hidden sizes from the config, 2 x 256 by default, ReLU, PyTorch
// default init; with the method's adapter, h <- ReLU(h + A(h)) after the trunk):
//   actor     trunk(s, f) [-> adapter] -> mean head, log_std head (rl/tanh_gaussian.h)
//   critics   Q1, Q2 (s, a, f) [-> adapter] -> 1, with Polyak-averaged targets Q1', Q2' (and
//             Polyak copies of the method's critic parameters, e.g. DA's hypernetworks).
//   alpha     exp(log alpha), learned towards the target entropy -|A| (or fixed).
// Update(batch), CleanRL's loop body:
//   (0) the method's own losses, and what this update's RL steps condition on
//   (1) + (2) a critic step on CriticLoss's pieces; with two GEMM threads, the two critics'
//       terms side by side (unless they share adapter weights, DMA*-SH's, read once for both)
//   (3) every policy_frequency-th update, policy_frequency times: an actor step on ActorLoss,
//       then a temperature step on TemperatureLoss
//   (4) every target_network_frequency-th update: Q'_j <- tau Q_j + (1 - tau) Q'_j
//
// Reproducible: the same config, dimensions, seed and batches give bit-identical updates.
#ifndef CTXRL_RL_SAC_H_
#define CTXRL_RL_SAC_H_

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "autodiff/var.h"
#include "base/rng.h"
#include "nn/adam.h"
#include "nn/adapted_mlp.h"
#include "nn/checkpoint.h"
#include "nn/linear.h"
#include "nn/named_step.h"
#include "nn/mlp.h"
#include "nn/parameter_set.h"
#include "nn/term_steps.h"
#include "rl/context_method.h"
#include "rl/replay_buffer.h"
#include "rl/sac_config.pb.h"
#include "rl/sac_losses.h"
#include "rl/tanh_gaussian.h"
#include "tensor/tensor.h"

namespace ctxrl::rl {

// What one update measured (means over the batch).
struct SacMetrics {
  int64_t update = 0;        // index of this update, from 0
  double critic_loss = 0.0;  // MSE(Q1, y) + MSE(Q2, y)
  double critic1_loss = 0.0;  // MSE(Q1, y)
  double critic2_loss = 0.0;  // MSE(Q2, y)
  double q1 = 0.0;           // mean Q1(s, a)
  double target = 0.0;       // mean y
  bool actor_updated = false;
  double actor_loss = 0.0;  // last actor step's loss (when actor_updated)
  double alpha_loss = 0.0;
  double alpha = 0.0;         // after the update
  double entropy = 0.0;       // -mean log pi(a|s) at the last actor step
  double context_loss = 0.0;  // the method's own loss (dynamics model, KL)
};

struct SacDimensions {
  int observation_dim = 0;
  int action_dim = 0;
  std::vector<double> action_minimum;  // [action_dim], finite
  std::vector<double> action_maximum;  // [action_dim], finite, > minimum
};

class SacLearner {
 public:
  // Networks initialised from Rng(seed) (actor, Q1, Q2 in this order, targets copied from
  // Q1, Q2, the method's target parameters from its critic ones); action noise from an
  // independent stream of the same seed. `method` (not owned, must outlive the learner)
  // conditions the networks and trains itself; null means none (DR). REQUIRES: a config that
  // passed ValidateSacConfig; dimensions >= 1 and bounds as stated; with the method's
  // adapter, the adapter's width is the trunk's (hidden_sizes' last).
  // `compiled_updates` runs the losses compiled (ExecutionConfig.compiled_updates).
  SacLearner(const SacConfig& config, const SacDimensions& dims, ContextMethod* method,
             uint64_t seed, bool compiled_updates = true);
  SacLearner(const SacLearner&) = delete;
  SacLearner& operator=(const SacLearner&) = delete;

  // One update on `batch` (rows as MultiContextReplayBuffer::Sample returns them). Errors:
  // InternalError "<loss> loss is <value> at update <n>" for a NaN or infinite critic, actor,
  // temperature or context loss; the offending step is not applied. REQUIRES: batch shapes
  // [B, observation_dim], [B, action_dim], [B, 1].
  absl::StatusOr<SacMetrics> Update(const TransitionBatch& batch);

  // Actions for the rows of `inputs` (observations [N, observation_dim], plus what the method
  // reads: contexts, windows): [N, action_dim] within the action bounds. Stochastic draws come from
  // the learner's acting stream; `deterministic` returns tanh(mean) * scale + bias.
  tensor::Tensor Act(const TransitionBatch& inputs, bool deterministic);

  // The TD target y of (1) for `batch`, [B, 1], drawing a' from the learner's noise stream.
  tensor::Tensor TdTarget(const TransitionBatch& batch);

  // Which parameters each loss reaches on `batch`: for SAC's "critic", "actor" and
  // "temperature" and the method's own loss ("method", when it has one), the checkpoint names
  // ("critic.q1.trunk.0.weight", "actor.method.…", "method.encoder.…") of every parameter with
  // a non-zero gradient, computed eagerly. Changes no parameter (the method's own randomness
  // advances). For tests and for checking a new method's wiring.
  std::map<std::string, std::vector<std::string>> LossReach(const TransitionBatch& batch);

  // Everything the learner's future depends on, as nn/checkpoint.h bytes: every network
  // (actor, critics, target critics, log alpha), the method's parameters, the state of every
  // optimizer (SAC's three and the method's), the noise streams (SAC's and the method's) and
  // the update count. A learner restored from them continues bit for bit as this one would.
  absl::StatusOr<std::string> SaveState() const;
  // Restores SaveState's bytes, all or nothing; `where` names them in errors (errors as
  // nn::RestoreCheckpoint, e.g. FailedPrecondition naming the first parameter whose shape
  // differs).
  absl::Status LoadState(absl::string_view state, absl::string_view where);
  // SaveState written atomically to `path`, and back (errors name the file).
  absl::Status SaveCheckpoint(const std::string& path) const;
  absl::Status LoadCheckpoint(const std::string& path);

  double alpha() const;
  double target_entropy() const { return target_entropy_; }
  int64_t updates() const { return updates_; }
  const nn::ParameterSet& actor_parameters() const { return actor_parameters_; }
  const nn::ParameterSet& critic_parameters() const { return critic_parameters_; }
  const nn::ParameterSet& target_critic_parameters() const { return target_parameters_; }
  // Everything the checkpoint holds, by role: "actor.", "critic.", "target_critic.",
  // "temperature.", "method." (the method's own).
  const nn::ParameterSet& checkpoint_parameters() const { return checkpoint_parameters_; }
  const autodiff::Var& log_alpha() const { return log_alpha_; }

 private:
  // What the losses read: the networks, and `conditioning` (the learner's own by default).
  SacModel Model(const std::vector<autodiff::Var>* conditioning = nullptr) const;
  // What SaveState saves, by pointer (the const overload only reads through them).
  nn::CheckpointContents Contents();
  // [rows, action_dim] standard-normal draws from `rng`.
  tensor::Tensor DrawNoise(int64_t rows, Rng& rng) const;
  // (Re)creates the loss steps (their traces capture the conditioning buffers); the critics'
  // terms side by side unless they share adapter weights.
  void MakeLossSteps();
  // Points conditioning_ at the method's conditioning inputs if it keeps them
  // (MethodUpdate::conditioning_kept), else copies them into buffers of its own; new loss steps
  // when their shapes or the kept buffers change.
  void SetConditioning(const std::vector<tensor::Tensor>& inputs, bool kept);
  // Update's steps (1)-(4): critics, actor and temperature, targets; `metrics` filled in.
  absl::Status RlSteps(const TransitionBatch& batch, SacMetrics& metrics);
  // Every optimizer with its checkpoint name.
  std::vector<std::pair<std::string, nn::Adam*>> Optimizers() const;

  SacConfig config_;
  bool compiled_updates_;
  SacDimensions dims_;
  ContextMethod* method_;
  NoContextMethod no_method_;
  std::vector<float> action_scale_;  // [A]
  std::vector<float> action_bias_;   // [A]
  double target_entropy_;

  std::unique_ptr<nn::AdaptedMlp> actor_;                            // heads "mean", "log_std"
  std::unique_ptr<nn::AdaptedMlp> q1_, q2_, q1_target_, q2_target_;  // head "q"
  autodiff::Var log_alpha_;                                          // [1]
  nn::ParameterSet actor_parameters_;        // the actor and the method's actor parameters
  nn::ParameterSet online_critic_[2];        // Q_i and the method's parameters of Q_i
  nn::ParameterSet target_critic_[2];        // their Polyak copies
  nn::ParameterSet critic_parameters_;       // online_critic_[0] then [1]
  nn::ParameterSet target_parameters_;       // target_critic_[0] then [1]
  nn::ParameterSet temperature_parameters_;  // log alpha
  nn::ParameterSet checkpoint_parameters_;   // all of the above and the method's own, by role
  std::unique_ptr<nn::Adam> actor_optimizer_;
  std::unique_ptr<nn::Adam> critic_optimizers_[2];  // of online_critic_[i]
  std::unique_ptr<nn::Adam> alpha_optimizer_;
  // the critic step, CriticLoss's pieces
  std::unique_ptr<nn::NamedStep<NextActionInputs, NextActionOutputs>> next_action_step_;
  std::unique_ptr<nn::TermSteps<TargetQInputs, TargetQOutputs>> target_q_steps_;
  std::unique_ptr<nn::NamedStep<SoftTdTargetInputs, SoftTdTargetOutputs>> soft_target_step_;
  std::unique_ptr<nn::TermSteps<CriticTermInputs, CriticTermOutputs>> critic_steps_;
  std::unique_ptr<nn::NamedStep<PolicyInputs, ActorOutputs>> actor_step_;
  std::unique_ptr<nn::NamedStep<PolicyInputs, LogProbOutputs>> log_prob_step_;
  std::unique_ptr<nn::NamedStep<TemperatureInputs, TemperatureOutputs>> temperature_step_;
  // This update's conditioning inputs, one copy that the three losses read in place (a compiled
  // loss captures conditioning_vars_, which alias these buffers), and the Vars.
  std::vector<tensor::Tensor> conditioning_;
  std::vector<autodiff::Var> conditioning_vars_;
  bool conditioning_shared_ = false;          // conditioning_ are the method's kept buffers
  tensor::Tensor next_noise_, policy_noise_;  // [B, A]
  tensor::Tensor temperature_input_;          // [1]
  Rng update_rng_;                            // noise for the updates
  Rng act_rng_;                               // noise for acting
  int64_t updates_ = 0;
};

}  // namespace ctxrl::rl

#endif  // CTXRL_RL_SAC_H_
