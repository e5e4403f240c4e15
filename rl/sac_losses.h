// File: rl/sac_losses.h
//
// What SAC computes (docs/methods.md, "SAC"; CleanRL's sac_continuous_action.py), as plain
// functions of named inputs and the networks, each written once for the eager and the compiled
// update (rl/sac.h runs them through nn::NamedStep):
//
//   CriticLoss   y = r + gamma d (min_j Q'_j(s', a') - alpha log pi(a'|s')),  a' ~ pi(s')
//                loss = MSE(Q1(s, a), y) + MSE(Q2(s, a), y)
//   ActorLoss    loss = mean(alpha log pi(a~|s) - min_j Q_j(s, a~)),  a~ ~ pi(s), critics frozen
//   TemperatureLoss  loss = exp(log alpha) * -(mean log pi(a~|s) + target entropy)
//
// `d` is the stored discount: 0 at a terminal state, 1 otherwise (a truncation bootstraps).
// The context of s' is that of s (one episode, one context), so every network reads the same
// conditioning. CriticLoss is composed of pieces, which the learner runs as steps of their own
// (nn/term_steps.h): NextAction; TargetQ, each target critic's value (TargetQs: both); then
// SoftTdTarget; then CriticTerm, each critic's term (CriticTerms: both). Composed, they compute
// CriticLoss's numbers bit for bit.
#ifndef CTXRL_RL_SAC_LOSSES_H_
#define CTXRL_RL_SAC_LOSSES_H_

#include <tuple>
#include <utility>
#include <vector>

#include "autodiff/var.h"
#include "nn/adapted_mlp.h"
#include "rl/context_method.h"
#include "rl/tanh_gaussian.h"

namespace ctxrl::rl {

// What the losses read besides their inputs (not owned).
struct SacModel {
  const nn::AdaptedMlp* actor = nullptr;             // heads "mean", "log_std"
  const nn::AdaptedMlp* critics[2] = {};             // Q1, Q2: head "q"
  const nn::AdaptedMlp* target_critics[2] = {};      // their Polyak averages
  const ContextMethod* method = nullptr;             // conditions every network
  const std::vector<autodiff::Var>* conditioning = nullptr;  // the method's inputs, constants
  const std::vector<float>* action_scale = nullptr;  // [A], (max - min) / 2
  const std::vector<float>* action_bias = nullptr;   // [A], (max + min) / 2
  double log_std_min = -5.0, log_std_max = 2.0;
  double discount = 0.99;                            // gamma
  autodiff::Var log_alpha;                           // [1], read without a gradient
  bool autotune_alpha = true;                        // else alpha = fixed_alpha
  double fixed_alpha = 0.0;
};

template <typename T>
struct CriticInputs {
  T observations;       // s [B, O]
  T actions;            // a [B, A]
  T rewards;            // r [B, 1]
  T discounts;          // d [B, 1]
  T next_observations;  // s' [B, O]
  T next_noise;         // the N(0, I) draws of a' [B, A]

  auto Fields() {
    return std::tie(observations, actions, rewards, discounts, next_observations, next_noise);
  }
};
template <typename T>
struct CriticOutputs {
  T loss;         // MSE(Q1, y) + MSE(Q2, y)
  T mean_q1;      // mean Q1(s, a)
  T mean_target;  // mean y

  auto Fields() { return std::tie(loss, mean_q1, mean_target); }
};
CriticOutputs<autodiff::Var> CriticLoss(const SacModel& model,
                                        const CriticInputs<autodiff::Var>& in);

template <typename T>
struct PolicyInputs {
  T observations;  // s [B, O]
  T noise;         // the N(0, I) draws of a~ [B, A]

  auto Fields() { return std::tie(observations, noise); }
};
template <typename T>
struct ActorOutputs {
  T loss;           // mean(alpha log pi - min_j Q_j)
  T mean_log_prob;  // mean log pi(a~|s) (minus the entropy)

  auto Fields() { return std::tie(loss, mean_log_prob); }
};
ActorOutputs<autodiff::Var> ActorLoss(const SacModel& model, const PolicyInputs<autodiff::Var>& in);

// mean log pi(a~|s) without a gradient: what the temperature step reads, from a fresh sample.
template <typename T>
struct LogProbOutputs {
  T mean_log_prob;

  auto Fields() { return std::tie(mean_log_prob); }
};
LogProbOutputs<autodiff::Var> MeanLogProb(const SacModel& model,
                                          const PolicyInputs<autodiff::Var>& in);

// exp(log alpha) * entropy_gap, entropy_gap = -(mean log pi + target entropy) [1] an input.
template <typename T>
struct TemperatureInputs {
  T entropy_gap;

  auto Fields() { return std::tie(entropy_gap); }
};
template <typename T>
struct TemperatureOutputs {
  T loss;

  auto Fields() { return std::tie(loss); }
};
TemperatureOutputs<autodiff::Var> TemperatureLoss(const autodiff::Var& log_alpha,
                                                  const TemperatureInputs<autodiff::Var>& in);

// ---- CriticLoss's pieces, without a gradient but for CriticTerm ----

// a' ~ pi(.|s') and log pi(a'|s').
template <typename T>
struct NextActionInputs {
  T next_observations, next_noise;

  auto Fields() { return std::tie(next_observations, next_noise); }
};
template <typename T>
struct NextActionOutputs {
  T next_actions;   // [B, A]
  T next_log_prob;  // [B, 1]

  auto Fields() { return std::tie(next_actions, next_log_prob); }
};
NextActionOutputs<autodiff::Var> NextAction(const SacModel& model,
                                            const NextActionInputs<autodiff::Var>& in);

// Q'_i(s', a') of target critic i (0 or 1), [B, 1].
template <typename T>
struct TargetQInputs {
  T next_observations, next_actions;

  auto Fields() { return std::tie(next_observations, next_actions); }
};
template <typename T>
struct TargetQOutputs {
  T q;

  auto Fields() { return std::tie(q); }
};
TargetQOutputs<autodiff::Var> TargetQ(const SacModel& model, int i,
                                      const TargetQInputs<autodiff::Var>& in);
// Both target critics' values, the adapter applied once for the pair where they share its
// weights (CriticsShareAdapter(model, /*target=*/true)).
std::vector<TargetQOutputs<autodiff::Var>> TargetQs(const SacModel& model,
                                                    const TargetQInputs<autodiff::Var>& in);

// y = r + gamma d (min(Q'_1, Q'_2) - alpha log pi(a'|s')), [B, 1].
template <typename T>
struct SoftTdTargetInputs {
  T rewards, discounts, q1_next, q2_next, next_log_prob;

  auto Fields() { return std::tie(rewards, discounts, q1_next, q2_next, next_log_prob); }
};
template <typename T>
struct SoftTdTargetOutputs {
  T target;       // y [B, 1]
  T mean_target;  // mean y

  auto Fields() { return std::tie(target, mean_target); }
};
SoftTdTargetOutputs<autodiff::Var> SoftTdTarget(const SacModel& model,
                                                const SoftTdTargetInputs<autodiff::Var>& in);

// Critic i's term of the critic loss, the target y given: MSE(Q_i(s, a), y).
template <typename T>
struct CriticTermInputs {
  T observations, actions, targets;

  auto Fields() { return std::tie(observations, actions, targets); }
};
template <typename T>
struct CriticTermOutputs {
  T loss;    // MSE(Q_i, y)
  T mean_q;  // mean Q_i(s, a)

  auto Fields() { return std::tie(loss, mean_q); }
};
CriticTermOutputs<autodiff::Var> CriticTerm(const SacModel& model, int i,
                                            const CriticTermInputs<autodiff::Var>& in);
// Both critics' terms, the adapter applied once for the pair where they share its weights.
std::vector<CriticTermOutputs<autodiff::Var>> CriticTerms(
    const SacModel& model, const CriticTermInputs<autodiff::Var>& in);

// y of CriticLoss for the given inputs ([B, 1], no gradient).
autodiff::Var TdTarget(const SacModel& model, const CriticInputs<autodiff::Var>& in);

// The policy's sample at `observations` (gradients to the actor unless `no_grad`).
SquashedGaussianSample SamplePolicy(const SacModel& model, const autodiff::Var& observations,
                                    const autodiff::Var& noise, bool no_grad);

// The actor's mean head at `observations` (before the squash), without a gradient: the
// deterministic action is tanh(mean) * scale + bias.
autodiff::Var PolicyMean(const SacModel& model, const autodiff::Var& observations);

// Whether the method's conditioning gives both critics (the online ones, or with `target` the
// target ones) the same adapter weights (DMA*-SH's shared ones): then their terms read them
// once for the pair, in one graph (nn::TermStructure's `shared`), and cannot run apart.
bool CriticsShareAdapter(const SacModel& model, bool target);

}  // namespace ctxrl::rl

#endif  // CTXRL_RL_SAC_LOSSES_H_
