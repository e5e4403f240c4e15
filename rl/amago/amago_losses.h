// File: rl/amago/amago_losses.h
//
// The two graphs of one Amago update (rl/amago/amago_agent.h), as functions of the networks and
// of named inputs, written once for the eager and the compiled path. Shapes: B sequences of
// T = K + 2 steps, L = K + 1 transitions, R = B * L rows, G discounts, C critics, A actions.
//
// ValueGraph (no gradient): AMAGO's no-grad quantities of the same forward pass, for the host
// to turn into TD targets, PopArt statistics and filter weights:
//   s = backbone(x)                  s_t for transition t, s_{t+1} for its target
//   q_buffer[c, r, g] = Q_c(s_t, a_t, gamma_g)                        (raw values)
//   value[r, g]       = mean_{k, c} Q_c(s_t, a_k ~ pi_g(s_t), gamma_g) (V for the advantage)
//   q_next[c, r, g]   = mean_k Q'_c(s_{t+1}, a'_k ~ pi'_g(s_{t+1}), gamma_g)
// "raw" is symexp(sum_i p_i b_i) for two-hot critics and the critic's output before PopArt for
// scalar ones (the host applies PopArt's unnormalisation to q_next).
//
// LossGraph: total = actor + critic_loss_weight * critic, through the shared backbone:
//   actor  = -sum_{r, g} w_actor[r, g] log pi_g(a_t | s_t)                (filtered BC)
//            - sum_{r, g} w_dpg[r, g] PopArt(min_c mean_k Q_c(sg(s_t), a_k ~ pi_g(s_t)))
//              (DPG, only when online_coeff > 0; critics frozen, gradient through the actions)
//   critic = sum_{c, r, g} w_critic[r, g] CE(Q_c(s_t, a_t, gamma_g), label[r, g])   (two-hot)
//            sum_{c, r, g} w_critic[r, g] (w_g Q_c + b_g - y_norm[r, g])^2          (scalar)
// The weights carry the masked means (valid transitions only), the coefficients and the filter.
#ifndef CTXRL_RL_AMAGO_AMAGO_LOSSES_H_
#define CTXRL_RL_AMAGO_AMAGO_LOSSES_H_

#include <tuple>

#include "autodiff/var.h"
#include "rl/amago/actor.h"
#include "rl/amago/amago_config.pb.h"
#include "rl/amago/backbone.h"
#include "rl/amago/critic_ensemble.h"
#include "tensor/tensor.h"

namespace ctxrl::rl::amago {

// What the graphs read besides their inputs (not owned; must outlive the graphs).
struct AmagoNetworks {
  const Backbone* backbone = nullptr;
  const Actor* actor = nullptr;
  const Actor* target_actor = nullptr;
  const CriticEnsemble* critics = nullptr;
  const CriticEnsemble* target_critics = nullptr;
  // constants: symlog horizons of the G discounts [G, 1], and the two-hot bin centres [bins]
  // (undefined for scalar critics)
  tensor::Tensor gamma_features;
  tensor::Tensor bin_centres;
};

// ValueGraph's inputs.
template <typename T>
struct ValueInputs {
  T inputs;        // [B, T, in], normalised
  T keep;          // [B, T, 1]
  T actions;       // [R, 1, A], buffer actions in [-1, 1]
  T value_noise;   // [R, K_value, G, A], N(0, 1)
  T target_noise;  // [R, K_target, G, A], N(0, 1)

  auto Fields() { return std::tie(inputs, keep, actions, value_noise, target_noise); }
};

// ValueGraph's outputs, none with a gradient.
template <typename T>
struct ValueOutputs {
  T q_buffer;  // [C, R, G]
  T value;     // [R, G]
  T q_next;    // [C, R, G]

  auto Fields() { return std::tie(q_buffer, value, q_next); }
};

ValueOutputs<autodiff::Var> ValueGraph(const AmagoNetworks& networks, const AmagoConfig& config,
                                       const ValueInputs<autodiff::Var>& in);

// LossGraph's inputs.
template <typename T>
struct LossInputs {
  T inputs;          // [B, T, in], normalised
  T keep;            // [B, T, 1]
  T actions;         // [R, 1, A]
  T pre_tanh;        // [R, 1, A], BufferActionTerms
  T log_jacobian;    // [R, 1, 1]
  T actor_weights;   // [R, G, 1]
  T critic_targets;  // two-hot labels [R, G, bins], or normalised targets [R, G, 1]
  T critic_weights;  // [R, G]
  T popart_w;        // [G, 1]
  T popart_b;        // [G, 1]
  T popart_mu;       // [G, 1]
  T popart_sigma;    // [G, 1]
  T dpg_noise;       // [R, K_value, G, A]
  T dpg_weights;     // [R, G, 1]

  auto Fields() {
    return std::tie(inputs, keep, actions, pre_tanh, log_jacobian, actor_weights, critic_targets,
                    critic_weights, popart_w, popart_b, popart_mu, popart_sigma, dpg_noise,
                    dpg_weights);
  }
};

// LossGraph's outputs, scalars.
template <typename T>
struct LossOutputs {
  T total;   // what the step trains on
  T actor;   // the filtered-BC actor loss
  T critic;  // the critic loss (unweighted)
  T dpg;     // the DPG loss (0 when online_coeff is 0)

  auto Fields() { return std::tie(total, actor, critic, dpg); }
};

LossOutputs<autodiff::Var> LossGraph(const AmagoNetworks& networks, const AmagoConfig& config,
                                     const LossInputs<autodiff::Var>& in);

// ActingGraph's inputs and outputs.
template <typename T>
struct ActingInputs {
  T inputs;  // [N, T, in], normalised
  T keep;    // [N, T, 1]

  auto Fields() { return std::tie(inputs, keep); }
};
template <typename T>
struct ActingOutputs {
  T mean;     // [N, A]
  T log_std;  // [N, A]

  auto Fields() { return std::tie(mean, log_std); }
};

// The acting policy's head on the last step, of the acting discount (the last head), no
// gradient.
ActingOutputs<autodiff::Var> ActingGraph(const AmagoNetworks& networks,
                                         const ActingInputs<autodiff::Var>& in);

}  // namespace ctxrl::rl::amago

#endif  // CTXRL_RL_AMAGO_AMAGO_LOSSES_H_
