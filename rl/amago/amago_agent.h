// File: rl/amago/amago_agent.h
//
// The recurrent Amago-style baseline (docs/methods.md, "Amago"): the paper's context-unaware
// in-context learner, AMAGO-2's MultiTaskAgent with a GRU trajectory encoder (Grigsby et al.,
// "AMAGO: Scalable In-Context Reinforcement Learning for Adaptive Agents" and "AMAGO-2: Breaking
// the Multi-Task Barrier in Meta-Reinforcement Learning with Transformers"). No explicit or
// inferred context reaches it: only its own recent trajectory.
//
//   backbone   per step [o_t, r_{t-1}, a_{t-1}] -> InputNorm -> MLP -> LayerNorm -> GRU ->
//              Linear -> LayerNorm = s_t (rl/amago/backbone.h), shared by actor and critics
//   actor      a tanh-Gaussian head per discount (rl/amago/actor.h); the last one acts
//   critics    C members x G discounts, two-hot (or scalar + PopArt) (rl/amago/critic_ensemble.h)
//   targets    a Polyak copy (tau) of the actor and of the critics; none of the backbone
// Update(batch), over every timestep of the batch's sequences (rl/amago/sequence_inputs.h):
//   (1) the input norm's statistics from the batch; the no-grad values of the forward pass:
//       Q(s_t, a_t), V(s_t) from K actions of pi, Q'(s_{t+1}, a' ~ pi'(s_{t+1}))
//   (2) TD targets y = 10 r + gamma d Q' reduced over a random subset of the ensemble
//       (rl/amago/td_target.h); PopArt statistics; two-hot labels (or normalised targets);
//       the filter f = 1[Q(s, a) - V(s) > 0]
//   (3) one step of actor + 10 * critic (rl/amago/amago_losses.h) with AdamW (learning rate
//       warmed up linearly), the gradient norm clipped, then the targets' Polyak update from the
//       pre-step weights and the optimizer step (AMAGO's order)
// Act(inputs): the backbone over the window of the K previous transitions and the current step,
// from a zero state (reset at episode starts), the acting head's tanh-Gaussian: its mean when
// deterministic, else a sample with EpsilonGreedy noise (rl/amago/exploration.h); actions are
// mapped from [-1, 1] onto the env's bounds.
//
// Reproducible: the same config, environment, seed and batches give the same updates.
#ifndef CTXRL_RL_AMAGO_AMAGO_AGENT_H_
#define CTXRL_RL_AMAGO_AMAGO_AGENT_H_

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "base/rng.h"
#include "nn/adam.h"
#include "nn/checkpoint.h"
#include "nn/named_step.h"
#include "nn/parameter_set.h"
#include "rl/agent.h"
#include "rl/amago/actor.h"
#include "rl/amago/amago_config.pb.h"
#include "rl/amago/amago_losses.h"
#include "rl/amago/backbone.h"
#include "rl/amago/critic_ensemble.h"
#include "rl/amago/exploration.h"
#include "rl/amago/input_norm.h"
#include "rl/amago/popart.h"
#include "rl/amago/sequence_inputs.h"
#include "rl/amago/two_hot.h"
#include "rl/replay_buffer.h"
#include "tensor/tensor.h"

namespace ctxrl::rl::amago {

// What one update measured.
struct AmagoMetrics {
  int64_t update = 0;         // index of this update, from 0
  double loss = 0.0;          // actor + critic_loss_weight * critic
  double actor_loss = 0.0;    // filtered BC term
  double critic_loss = 0.0;   // masked mean over members, discounts and transitions
  double dpg_loss = 0.0;      // 0 unless online_coeff > 0
  double target = 0.0;        // mean TD target of the acting discount (raw, x reward_multiplier)
  double approved = 0.0;      // fraction of buffer actions the binary filter approves
  double gradient_norm = 0.0; // before clipping
  double learning_rate = 0.0;
  int64_t valid_transitions = 0;
};

class AmagoAgent final : public Agent {
 public:
  // Validates `config` (ValidateAmagoConfig's InvalidArgument naming the field) and the
  // environment (InvalidArgument for missing dimensions or bounds), then builds the agent.
  static absl::StatusOr<std::unique_ptr<AmagoAgent>> Create(const AmagoConfig& config,
                                                            const AgentEnvironment& environment);
  // Networks from Rng(environment.seed): backbone, actor, critics in this order, targets copied;
  // update noise, subsets, acting noise and exploration from their own streams of that seed.
  // REQUIRES: what Create checks.
  AmagoAgent(const AmagoConfig& config, const AgentEnvironment& environment);
  AmagoAgent(const AmagoAgent&) = delete;
  AmagoAgent& operator=(const AmagoAgent&) = delete;

  std::string name() const override { return name_; }
  // The name results carry ("Amago", or "Amago (reduced)" for the reduced preset).
  void set_name(std::string name) { name_ = std::move(name); }
  // AmagoMetrics of the last update.
  std::vector<Diagnostic> LastDiagnostics() const override;
  int window() const override { return window_; }
  // Update and its measurements. InternalError "<what> is <value> at update <n>" for a
  // non-finite loss or gradient norm (that step is not applied). REQUIRES: a replay batch with
  // windows of window() tokens (MultiContextReplayBuffer::Sample).
  absl::Status Update(const TransitionBatch& batch) override;
  absl::StatusOr<AmagoMetrics> UpdateWithMetrics(const TransitionBatch& batch);
  // Actions [N, action_dim] within the env's bounds. REQUIRES: inputs with windows of window()
  // tokens (rl/acting_windows.h).
  tensor::Tensor Act(const TransitionBatch& inputs, bool deterministic) override;
  // Every network (targets included), the input norm's and PopArt's statistics, AdamW's
  // state, the noise streams, the update count (hence the learning-rate warm-up) and the
  // exploration schedule.
  absl::StatusOr<std::string> SaveState() const override;
  absl::Status LoadState(absl::string_view state, absl::string_view where) override;

  const AmagoConfig& config() const { return config_; }
  int num_gammas() const { return static_cast<int>(gammas_.size()); }
  int64_t updates() const { return updates_; }
  // What AdamW trains: "backbone.…", "actor.…", "critics.…".
  const nn::ParameterSet& trainable_parameters() const { return trainable_; }
  // trainable_parameters() and "target_actor.…", "target_critics.…", "input_norm.…",
  // "popart.…".
  const nn::ParameterSet& checkpoint_parameters() const { return checkpoint_; }
  const nn::ParameterSet& actor_parameters() const { return actor_->parameters(); }
  const nn::ParameterSet& target_actor_parameters() const { return target_actor_->parameters(); }
  const nn::ParameterSet& critic_parameters() const { return critics_->parameters(); }
  const nn::ParameterSet& target_critic_parameters() const {
    return target_critics_->parameters();
  }
  const InputNorm& input_norm() const { return *input_norm_; }
  const PopArt& popart() const { return *popart_; }
  const EpsilonGreedy& exploration() const { return *exploration_; }

 private:
  // The learning rate of update `update` (linear warm-up, then constant).
  double LearningRate(int64_t update) const;

  AmagoConfig config_;
  int window_;
  int observation_dim_, action_dim_;
  std::vector<double> gammas_;
  ActionScaling scaling_;
  std::unique_ptr<TwoHotBins> bins_;  // two-hot critics only

  std::unique_ptr<InputNorm> input_norm_;
  std::unique_ptr<Backbone> backbone_;
  std::unique_ptr<Actor> actor_, target_actor_;
  std::unique_ptr<CriticEnsemble> critics_, target_critics_;
  std::unique_ptr<PopArt> popart_;
  AmagoNetworks networks_;
  nn::ParameterSet trainable_;
  nn::ParameterSet checkpoint_;
  std::vector<autodiff::Var> trainable_vars_;
  std::unique_ptr<nn::Adam> optimizer_;
  using ValueStep = nn::NamedStep<ValueInputs, ValueOutputs>;
  using LossStep = nn::NamedStep<LossInputs, LossOutputs>;
  using ActingStep = nn::NamedStep<ActingInputs, ActingOutputs>;
  std::unique_ptr<ValueStep> value_step_;
  std::unique_ptr<LossStep> loss_step_;
  std::unique_ptr<ActingStep> acting_step_;
  std::unique_ptr<EpsilonGreedy> exploration_;
  // What SaveState saves, by pointer (SaveState only reads through them).
  nn::CheckpointContents Contents();

  Rng update_rng_;  // value, target and DPG noise
  Rng subset_rng_;  // the ensemble subsets of the TD targets
  Rng act_rng_;     // acting samples
  int64_t updates_ = 0;
  std::string name_ = "Amago";
  std::optional<AmagoMetrics> last_metrics_;
};

// An AgentFactory building AmagoAgent::Create(config, environment), named `name`.
AgentFactory AmagoAgentFactory(const AmagoConfig& config, std::string name = "Amago");

}  // namespace ctxrl::rl::amago

#endif  // CTXRL_RL_AMAGO_AMAGO_AGENT_H_
