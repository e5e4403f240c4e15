#include "contextual/dynamics_model.h"

#include <vector>

#include "autodiff/ops/ops.h"
#include "contextual/method_config.h"
#include "nn/adapter.h"

namespace ctxrl::contextual {

DynamicsModel::DynamicsModel(const MethodConfig& config, int64_t observation_dim,
                             int64_t action_dim, int64_t z_dim, Rng& init) {
  const bool shared = config.context_use() == CONTEXT_USE_SHARED_HYPERNETWORK;
  const std::vector<int64_t> hidden = DynamicsHiddenSizes(config.dynamics());
  network_ = std::make_unique<nn::AdaptedMlp>(
      observation_dim + action_dim + (shared ? 0 : z_dim), hidden,
      std::vector<nn::HeadSpec>{{"delta", observation_dim}}, /*adapter_slot=*/shared, init);
  parameters_.Extend("network", network_->parameters());
  if (shared) {
    hypernetwork_ = std::make_unique<nn::HyperNetwork>(
        z_dim, nn::AdapterParameterShapes(hidden.back(), config.adapter().bottleneck()), init,
        HypernetworkHiddenSizes(config.adapter()));
    parameters_.Extend("hypernetwork", hypernetwork_->parameters());
  }
}

autodiff::Var DynamicsModel::Predict(const autodiff::Var& s, const autodiff::Var& a,
                                     const autodiff::Var& z,
                                     const nn::GeneratedWeights<float>& formed) const {
  if (shared()) {
    nn::FactoredWeights<float> weights = hypernetwork_->Factored(z);
    weights.formed = formed;
    return network_->Forward(autodiff::Concat(std::vector<autodiff::Var>{s, a}, 1), weights)[0];
  }
  return network_->Forward(autodiff::Concat(std::vector<autodiff::Var>{s, a, z}, 1))[0];
}

autodiff::Var DynamicsModel::Loss(const autodiff::Var& s, const autodiff::Var& a,
                                  const autodiff::Var& z, const autodiff::Var& delta,
                                  const nn::GeneratedWeights<float>& formed) const {
  return autodiff::Mse(Predict(s, a, z, formed), delta);
}

}  // namespace ctxrl::contextual
