// File: contextual/dynamics_model.h
//
// The forward dynamics model whose loss is the only signal that trains the inferred-context
// encoder (paper §4.1, Eq. 1; §4.2, Eq. 3; docs/methods.md, "dynamics model"). It predicts the
// state difference from the state and action, with the inferred context z in one of two ways:
//   CONTEXT_USE_CONCAT               Δŝ = f(s, a, z): z appended to the input (DMA, DMA*);
//   CONTEXT_USE_SHARED_HYPERNETWORK  Δŝ = f_ω(s, a), ω = h(z): the model's own hypernetwork
//                                    z → 64 → 64 → the weights of the adapter after its trunk
//                                    (DMA*-SH; the same ω, formed and detached, is what SAC's
//                                    actor and critics apply).
// The trunk is 2 × 256 (DynamicsConfig), ReLU; the loss is MSE(Δŝ, s' − s) over batch and
// state dimensions, in raw units.
#ifndef CTXRL_CONTEXTUAL_DYNAMICS_MODEL_H_
#define CTXRL_CONTEXTUAL_DYNAMICS_MODEL_H_

#include <cstdint>
#include <memory>

#include "autodiff/var.h"
#include "base/rng.h"
#include "contextual/method_config.pb.h"
#include "nn/adapted_mlp.h"
#include "nn/hypernetwork.h"
#include "nn/parameter_set.h"

namespace ctxrl::contextual {

class DynamicsModel {
 public:
  // Parameters drawn from `init`: the network, then the hypernetwork (shared use only), both
  // PyTorch-initialised. REQUIRES: a validated config; dimensions >= 1.
  DynamicsModel(const MethodConfig& config, int64_t observation_dim, int64_t action_dim,
                int64_t z_dim, Rng& init);

  // Δŝ [B, observation_dim] for s [B, observation_dim], a [B, action_dim] and z [B, z_dim].
  // With the shared hypernetwork the adapter runs on the factored weights (this model is the
  // consumer whose loss trains the hypernetwork; nn/hypernetwork.h). `formed`, if not empty:
  // nn::FormAdapterWeights of the hypernetwork's weights for this z, formed as constants for
  // the RL networks, which the adapter's forward reads (FactoredWeights::formed).
  autodiff::Var Predict(const autodiff::Var& s, const autodiff::Var& a, const autodiff::Var& z,
                        const nn::GeneratedWeights<float>& formed = {}) const;
  // The mean squared error of Predict against Δs = s' − s [B, observation_dim], [1].
  autodiff::Var Loss(const autodiff::Var& s, const autodiff::Var& a, const autodiff::Var& z,
                     const autodiff::Var& delta,
                     const nn::GeneratedWeights<float>& formed = {}) const;

  bool shared() const { return hypernetwork_ != nullptr; }
  // The shared hypernetwork. REQUIRES: shared().
  const nn::HyperNetwork& hypernetwork() const { return *hypernetwork_; }
  const nn::ParameterSet& parameters() const { return parameters_; }

 private:
  std::unique_ptr<nn::AdaptedMlp> network_;
  std::unique_ptr<nn::HyperNetwork> hypernetwork_;
  nn::ParameterSet parameters_;
};

}  // namespace ctxrl::contextual

#endif  // CTXRL_CONTEXTUAL_DYNAMICS_MODEL_H_
