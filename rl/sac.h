// File: rl/sac.h
//
// Soft Actor-Critic (Haarnoja et al. 2018) as CleanRL's sac_continuous_action.py
// (docs/methods.md, "SAC"), for the contextual setting: a ContextMethod (rl/context_method.h)
// conditions every network with features f appended to its input and/or the weights of an
// adapter after its trunk (DR: neither).
//
// Networks (nn/adapted_mlp.h; hidden sizes from the config, 2 x 256 by default, ReLU, PyTorch
// default init; with the method's adapter, h <- ReLU(h + A(h)) after the trunk):
//   actor     trunk(s, f) [-> adapter] -> mean head, log_std head;
//             log_std = min + (max - min) (tanh(raw) + 1) / 2   (in [-5, 2])
//             u = mean + exp(log_std) * eps, eps ~ N(0, I);  a = tanh(u) * scale + bias
//             log pi(a|s) = sum_j [log N(u_j; mean_j, std_j) - log(scale_j (1 - tanh(u_j)^2) +
//             1e-6)]
//   critics   Q1, Q2 (s, a, f) [-> adapter] -> 1, with Polyak-averaged targets Q1', Q2' (and
//             Polyak copies of the method's critic parameters, e.g. DA's hypernetworks).
//   alpha     exp(log alpha), learned towards the target entropy -|A| (or fixed).
// Update(batch), CleanRL's loop body:
//   (0) the method's own losses, and what this update's RL steps condition on
//   (1) y = r + gamma * discount * (min_j Q'_j(s', a') - alpha log pi(a'|s')),  a' ~ pi(s')
//   (2) critic step on MSE(Q1, y) + MSE(Q2, y); with two GEMM threads, the two critics' parts
//       side by side (unless they share adapter weights, DMA*-SH's, read once for both)
//   (3) every policy_frequency-th update, policy_frequency times: actor step on
//       mean(alpha log pi(a|s) - min_j Q_j(s, a)), then temperature step on
//       -mean(alpha (log pi(a|s) + target_entropy))
//   (4) every target_network_frequency-th update: Q'_j <- tau Q_j + (1 - tau) Q'_j
// `discount` is the stored one: 0 at a terminal state, 1 otherwise (truncation bootstraps).
//
// Reproducible: the same config, dimensions, seed and batches give bit-identical updates.
#ifndef CTXRL_RL_SAC_H_
#define CTXRL_RL_SAC_H_

#include <cstdint>
#include <limits>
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
#include "nn/loss_step.h"
#include "nn/mlp.h"
#include "nn/parameter_set.h"
#include "rl/context_method.h"
#include "rl/replay_buffer.h"
#include "rl/sac_config.pb.h"
#include "tensor/tensor.h"

namespace ctxrl::rl {

// log_std = min + (max - min) * (tanh(raw) + 1) / 2, elementwise; any shape.
autodiff::Var SquashLogStd(const autodiff::Var& raw, double log_std_min, double log_std_max);

// A reparameterised tanh-Gaussian sample and its log-density.
struct SquashedGaussianSample {
  autodiff::Var action;    // [B, A], tanh(u) * scale + bias
  autodiff::Var log_prob;  // [B, 1], log pi(action) (density w.r.t. the action, summed over A)
};

// u = mean + exp(log_std) * noise, action = tanh(u) * scale + bias, with the log-density
// CleanRL computes (the 1e-6 keeps the log finite at |tanh(u)| = 1). mean, log_std: [B, A];
// noise: [B, A] standard-normal draws (a constant, or an input of a traced loss); scale, bias:
// [A] (action bounds (max - min) / 2 and (max + min) / 2). Gradients flow to mean and log_std.
SquashedGaussianSample SampleSquashedGaussian(const autodiff::Var& mean,
                                              const autodiff::Var& log_std,
                                              const autodiff::Var& noise,
                                              const std::vector<float>& scale,
                                              const std::vector<float>& bias);

// What one update measured (means over the batch).
struct SacMetrics {
  int64_t update = 0;        // index of this update, from 0
  double critic_loss = 0.0;  // MSE(Q1, y) + MSE(Q2, y)
  // each term, where the two critics step apart (CriticStepsSideBySide); NaN where one graph
  // steps both (a shared adapter)
  double critic1_loss = std::numeric_limits<double>::quiet_NaN();
  double critic2_loss = std::numeric_limits<double>::quiet_NaN();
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
  SacLearner(const SacConfig& config, const SacDimensions& dims, ContextMethod* method,
             uint64_t seed);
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
  struct CriticLossInputs;
  struct NextActionInputs;
  struct TargetQInputs;
  struct SoftTargetInputs;
  struct OneCriticLossInputs;
  struct PolicyLossInputs;
  struct ActorOutput {
    autodiff::Var mean;     // [B, A]
    autodiff::Var log_std;  // [B, A]
  };
  // The method's conditioning of `network` from the traced conditioning inputs; with
  // `no_grad`, computed as constants (critics inside the actor loss).
  Conditioning Condition(SacNetwork network, absl::Span<const autodiff::Var> inputs,
                         bool no_grad) const;
  ActorOutput ActorForward(const autodiff::Var& observations, const Conditioning& c) const;
  // Q(s, a) of one critic, [B, 1]. `frozen` uses its weights as constants (no gradient to the
  // critic, for the actor loss).
  static autodiff::Var CriticForward(const nn::AdaptedMlp& critic,
                                     const autodiff::Var& observations,
                                     const autodiff::Var& actions, const Conditioning& c,
                                     bool frozen);
  // {Q_a(s, a), Q_b(s, a)}: CriticForward of each, or, when their conditionings hold the same
  // adapter weights, both through one adapter application (nn::AdaptedMlp::
  // ForwardSharingAdapter: the weights are read once for the pair).
  static std::pair<autodiff::Var, autodiff::Var> CriticPair(
      const nn::AdaptedMlp& a, const nn::AdaptedMlp& b, const autodiff::Var& observations,
      const autodiff::Var& actions, const Conditioning& ca, const Conditioning& cb, bool frozen);
  // The adapter weights both conditionings hold, if they hold the same ones (DMA*-SH's), else
  // null.
  static const nn::GeneratedWeights<float>* SharedAdapterWeights(const Conditioning& a,
                                                                 const Conditioning& b);
  // Whether the critics' conditioning on the current conditioning inputs shares adapter
  // weights: then one critic loss over both reads them once (CriticLossGraph); else each
  // critic gets a loss step of its own, and the two run side by side (CriticStepsSideBySide).
  bool CriticsShareAdapter() const;
  // What SaveState saves, by pointer (the const overload only reads through them).
  nn::CheckpointContents Contents();
  // [rows, action_dim] standard-normal draws from `rng`.
  tensor::Tensor DrawNoise(int64_t rows, Rng& rng) const;
  SquashedGaussianSample SamplePolicy(const autodiff::Var& observations, const Conditioning& c,
                                      const autodiff::Var& noise) const;
  // exp(log alpha) without a gradient (or the fixed alpha), [1].
  autodiff::Var AlphaVar() const;
  // a' ~ pi(.|s') with log pi(a'|s'), without a gradient.
  SquashedGaussianSample NextActionGraph(const autodiff::Var& next_observations,
                                         const autodiff::Var& next_noise,
                                         absl::Span<const autodiff::Var> conditioning) const;
  // y = r + gamma·d·(min(Q'_1, Q'_2) - alpha log pi(a'|s')), [B, 1], without a gradient.
  autodiff::Var SoftTdTargetGraph(const autodiff::Var& rewards, const autodiff::Var& discounts,
                                  const autodiff::Var& q1, const autodiff::Var& q2,
                                  const autodiff::Var& next_log_prob) const;
  // y of (1), [B, 1], without a gradient: the two above around the target critics.
  autodiff::Var TdTargetGraph(const autodiff::Var& rewards, const autodiff::Var& discounts,
                              const autodiff::Var& next_observations,
                              const autodiff::Var& next_noise,
                              absl::Span<const autodiff::Var> conditioning) const;
  // The three losses as functions of their named inputs (CriticLossInputs, PolicyLossInputs
  // in sac.cc), written once for the eager and the compiled update: {critic loss, mean Q1,
  // mean y}; {actor loss, mean log pi}; {mean log pi} of a fresh sample, without a gradient
  // (for the temperature step).
  std::vector<autodiff::Var> CriticLossGraph(const std::vector<autodiff::Var>& in) const;
  // Critic i's part of the critic loss, the target given (OneCriticLossInputs): {MSE(Q_i, y),
  // mean Q_i}.
  std::vector<autodiff::Var> OneCriticLossGraph(int i, const std::vector<autodiff::Var>& in) const;
  std::vector<autodiff::Var> ActorLossGraph(const std::vector<autodiff::Var>& in) const;
  std::vector<autodiff::Var> LogProbGraph(const std::vector<autodiff::Var>& in) const;
  // (Re)creates the critic, actor and log-probability LossSteps (their traces capture the
  // conditioning buffers).
  void MakeLossSteps();
  // Points conditioning_ at the method's conditioning inputs if it keeps them
  // (MethodUpdate::conditioning_kept), else copies them into buffers of its own; new loss steps
  // when their shapes or the kept buffers change.
  void SetConditioning(const std::vector<tensor::Tensor>& inputs, bool kept);
  // Update's steps (1)-(4): critics, actor and temperature, targets; `metrics` filled in.
  absl::Status RlSteps(const TransitionBatch& batch, SacMetrics& metrics);
  // Steps (1) + (2) with a loss step per critic: y (its two target critics at once on two GEMM
  // threads), then both critics at once, each with its own optimizer (one after the other on
  // one thread); the same numbers.
  absl::Status CriticStepsSideBySide(const TransitionBatch& batch, SacMetrics& metrics);
  // Every optimizer with its checkpoint name.
  std::vector<std::pair<std::string, nn::Adam*>> Optimizers() const;

  SacConfig config_;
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
  // the critic step: one loss over both critics when they share adapter weights (critic_step_),
  // else the TD target in three steps (a', each target critic's Q, y) and a loss per critic
  std::unique_ptr<nn::LossStep> critic_step_;
  std::unique_ptr<nn::LossStep> next_action_step_;
  std::unique_ptr<nn::LossStep> target_q_steps_[2];
  std::unique_ptr<nn::LossStep> soft_target_step_;
  std::unique_ptr<nn::LossStep> one_critic_steps_[2];
  std::unique_ptr<nn::LossStep> actor_step_;
  std::unique_ptr<nn::LossStep> log_prob_step_;
  std::unique_ptr<nn::LossStep> temperature_step_;
  // the losses' inputs (CriticLossInputs, PolicyLossInputs flattened), reused across updates
  std::vector<tensor::Tensor> critic_inputs_, policy_inputs_;
  std::vector<tensor::Tensor> next_action_inputs_, target_q_inputs_, soft_target_inputs_;
  std::vector<tensor::Tensor> one_critic_inputs_;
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
