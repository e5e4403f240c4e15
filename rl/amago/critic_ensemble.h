// File: rl/amago/critic_ensemble.h
//
// AMAGO's critic ensemble (amago/nets/actor_critic.py NCritics / NCriticsTwoHot on
// _EinMixEnsemble): C members with independent weights, each an MLP on
//   [s_rep, symlog(1 / clamp(1 - gamma, 1e-6, 1)), clamp(action, -0.999, 0.999)]
// (256 -> 256, leaky ReLU) ending in `outputs` values: num_bins logits (two-hot) or 1 (scalar).
// Every discount is a column of the same critic, told apart by its input feature, so one
// forward evaluates all G discounts (and several sampled actions per discount) at once.
// Initialisation is einops EinMix's: weights U(±sqrt(3 / fan_in)), biases U(±sqrt(1 / fan_in)).
//
// The first layer is applied by parts, W1 [s; g; a] = W_s s + W_g g + W_a a: the state part,
// by far the widest, is computed once per timestep and broadcast over the columns (discounts
// times sampled actions) instead of once per column. Same function, fewer products.
#ifndef CTXRL_RL_AMAGO_CRITIC_ENSEMBLE_H_
#define CTXRL_RL_AMAGO_CRITIC_ENSEMBLE_H_

#include <cstdint>
#include <vector>

#include "autodiff/var.h"
#include "base/rng.h"
#include "nn/parameter_set.h"
#include "rl/amago/amago_config.pb.h"
#include "tensor/tensor.h"

namespace ctxrl::rl::amago {

template <typename T>
struct CriticEnsembleWeights {
  // the first layer, by input part (together the [C, D + 1 + A, H0] weight of one Linear)
  autodiff::BasicVar<T> w_state;   // [C, D, H0]
  autodiff::BasicVar<T> w_gamma;   // [C, 1, H0]
  autodiff::BasicVar<T> w_action;  // [C, A, H0]
  autodiff::BasicVar<T> b_in;      // [C, 1, H0]
  // the following layers, the last one the output: [C, H_l, H_{l+1}] and [C, 1, H_{l+1}]
  std::vector<autodiff::BasicVar<T>> w;
  std::vector<autodiff::BasicVar<T>> b;
};

// Every member's outputs for R states and M columns: states [R, D]; actions [R, M, A], or
// [R, 1, A] for one action shared by every column; gamma_features [M, 1], the discount input
// of each column -> [C, R, M, outputs]. CHECK-fails naming the shapes when they do not fit.
template <typename T>
autodiff::BasicVar<T> CriticEnsembleForward(const CriticEnsembleWeights<T>& weights,
                                            const autodiff::BasicVar<T>& states,
                                            const autodiff::BasicVar<T>& actions,
                                            const autodiff::BasicVar<T>& gamma_features);

// symlog(1 / clamp(1 - gamma, 1e-6, 1)) of each discount, repeated `repeats` times in order
// (sample-major, as SampleTanhGaussian orders its columns): [repeats * G, 1].
tensor::Tensor GammaFeatures(const std::vector<double>& gammas, int repeats = 1);

class CriticEnsemble {
 public:
  // C = config.num_critics() members, hidden widths CriticHiddenSizes(config), drawn from
  // `rng` layer by layer (weight, then bias). REQUIRES: a validated config; dims >= 1.
  CriticEnsemble(const AmagoConfig& config, int64_t state_dim, int64_t action_dim,
                 int64_t outputs, Rng& rng);

  // CriticEnsembleForward with this ensemble's weights; `frozen` reads them as constants (no
  // gradient reaches the critics: the DPG term's copy of the critics).
  autodiff::Var Forward(const autodiff::Var& states, const autodiff::Var& actions,
                        const autodiff::Var& gamma_features, bool frozen = false) const;

  int num_critics() const { return num_critics_; }
  int64_t outputs() const { return outputs_; }
  // "in.state", "in.gamma", "in.action", "in.bias", then "<l>.weight", "<l>.bias".
  const nn::ParameterSet& parameters() const { return parameters_; }

 private:
  int num_critics_;
  int64_t outputs_;
  CriticEnsembleWeights<float> weights_;
  nn::ParameterSet parameters_;
};

}  // namespace ctxrl::rl::amago

#endif  // CTXRL_RL_AMAGO_CRITIC_ENSEMBLE_H_
