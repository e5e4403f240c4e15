#include "rl/amago/critic_ensemble.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "autodiff/ops/ops.h"
#include "base/check.h"
#include "rl/amago/amago_config.h"
#include "rl/amago/two_hot.h"

namespace ctxrl::rl::amago {

template <typename T>
autodiff::BasicVar<T> CriticEnsembleForward(const CriticEnsembleWeights<T>& weights,
                                            const autodiff::BasicVar<T>& states,
                                            const autodiff::BasicVar<T>& actions,
                                            const autodiff::BasicVar<T>& gamma_features) {
  using V = autodiff::BasicVar<T>;
  const int64_t c = weights.w_state.dim(0), h0 = weights.w_state.dim(2);
  const int64_t r = states.dim(0), m = gamma_features.dim(0);
  CTXRL_CHECK(states.rank() == 2 && states.dim(1) == weights.w_state.dim(1) &&
              actions.rank() == 3 && actions.dim(0) == r &&
              (actions.dim(1) == 1 || actions.dim(1) == m) &&
              actions.dim(2) == weights.w_action.dim(1) && gamma_features.rank() == 2 &&
              gamma_features.dim(1) == 1)
      << "critic ensemble: states " << states.ShapeString() << " actions "
      << actions.ShapeString() << " gamma features " << gamma_features.ShapeString()
      << " for w_state " << weights.w_state.ShapeString() << " w_action "
      << weights.w_action.ShapeString();
  const int64_t ma = actions.dim(1);
  // W_s s once per state, W_a a once per (state, action), W_g g + b once per column
  const V hs = autodiff::Reshape(autodiff::BatchedMatMul(states, weights.w_state), {c, r, 1, h0});
  const V clipped = autodiff::Clamp(actions, -0.999, 0.999);
  const V ha = autodiff::Reshape(
      autodiff::BatchedMatMul(autodiff::Reshape(clipped, {r * ma, actions.dim(2)}),
                              weights.w_action),
      {c, r, ma, h0});
  const V hg = autodiff::Reshape(
      autodiff::BatchedMatMul(gamma_features, weights.w_gamma) + weights.b_in, {c, 1, m, h0});
  V h = autodiff::Reshape(autodiff::LeakyRelu((hs + ha) + hg), {c, r * m, h0});
  for (size_t l = 0; l < weights.w.size(); ++l) {
    h = autodiff::BatchedMatMul(h, weights.w[l]) + weights.b[l];
    if (l + 1 < weights.w.size()) h = autodiff::LeakyRelu(h);
  }
  return autodiff::Reshape(h, {c, r, m, h.dim(2)});
}

template autodiff::BasicVar<float> CriticEnsembleForward(const CriticEnsembleWeights<float>&,
                                                         const autodiff::BasicVar<float>&,
                                                         const autodiff::BasicVar<float>&,
                                                         const autodiff::BasicVar<float>&);
template autodiff::BasicVar<double> CriticEnsembleForward(const CriticEnsembleWeights<double>&,
                                                          const autodiff::BasicVar<double>&,
                                                          const autodiff::BasicVar<double>&,
                                                          const autodiff::BasicVar<double>&);

tensor::Tensor GammaFeatures(const std::vector<double>& gammas, int repeats) {
  const int64_t g = static_cast<int64_t>(gammas.size());
  tensor::Tensor features = tensor::Tensor::Empty({repeats * g, 1});
  for (int k = 0; k < repeats; ++k) {
    for (int64_t i = 0; i < g; ++i) {
      const double horizon = 1.0 / std::clamp(1.0 - gammas[static_cast<size_t>(i)], 1e-6, 1.0);
      features[k * g + i] = static_cast<float>(Symlog(horizon));
    }
  }
  return features;
}

namespace {

// EinMix's initialisation of one [C, in, out] layer and its [C, 1, out] bias
tensor::Tensor UniformBound(const tensor::Shape& shape, double bound, Rng& rng) {
  tensor::Tensor t = tensor::Tensor::Empty(shape);
  rng.FillUniform(absl::MakeSpan(t.data(), t.size()), static_cast<float>(-bound),
                  static_cast<float>(bound));
  return t;
}

}  // namespace

CriticEnsemble::CriticEnsemble(const AmagoConfig& config, int64_t state_dim, int64_t action_dim,
                               int64_t outputs, Rng& rng)
    : num_critics_(config.num_critics()), outputs_(outputs) {
  CTXRL_CHECK(state_dim >= 1 && action_dim >= 1 && outputs >= 1)
      << "CriticEnsemble(" << state_dim << ", " << action_dim << ", " << outputs << ")";
  const int64_t c = num_critics_;
  std::vector<int64_t> widths = CriticHiddenSizes(config);
  widths.push_back(outputs);
  // the first layer is one [C, D + 1 + A, H0] draw, then cut into its input parts
  const int64_t in = state_dim + 1 + action_dim, h0 = widths[0];
  const tensor::Tensor w1 = UniformBound({c, in, h0}, std::sqrt(3.0 / in), rng);
  const tensor::Tensor b1 = UniformBound({c, 1, h0}, std::sqrt(1.0 / in), rng);
  tensor::Tensor ws = tensor::Tensor::Empty({c, state_dim, h0});
  tensor::Tensor wg = tensor::Tensor::Empty({c, 1, h0});
  tensor::Tensor wa = tensor::Tensor::Empty({c, action_dim, h0});
  for (int64_t k = 0; k < c; ++k) {
    const float* src = w1.data() + k * in * h0;
    std::copy(src, src + state_dim * h0, ws.data() + k * state_dim * h0);
    std::copy(src + state_dim * h0, src + (state_dim + 1) * h0, wg.data() + k * h0);
    std::copy(src + (state_dim + 1) * h0, src + in * h0, wa.data() + k * action_dim * h0);
  }
  weights_.w_state = parameters_.Add("in.state", ws);
  weights_.w_gamma = parameters_.Add("in.gamma", wg);
  weights_.w_action = parameters_.Add("in.action", wa);
  weights_.b_in = parameters_.Add("in.bias", b1);
  for (size_t l = 0; l + 1 < widths.size(); ++l) {
    const int64_t fan_in = widths[l], out = widths[l + 1];
    const std::string name = std::to_string(l + 1);
    weights_.w.push_back(parameters_.Add(
        name + ".weight", UniformBound({c, fan_in, out}, std::sqrt(3.0 / fan_in), rng)));
    weights_.b.push_back(
        parameters_.Add(name + ".bias", UniformBound({c, 1, out}, std::sqrt(1.0 / fan_in), rng)));
  }
}

autodiff::Var CriticEnsemble::Forward(const autodiff::Var& states, const autodiff::Var& actions,
                                      const autodiff::Var& gamma_features, bool frozen) const {
  if (!frozen) return CriticEnsembleForward(weights_, states, actions, gamma_features);
  CriticEnsembleWeights<float> constant;
  constant.w_state = autodiff::Detach(weights_.w_state);
  constant.w_gamma = autodiff::Detach(weights_.w_gamma);
  constant.w_action = autodiff::Detach(weights_.w_action);
  constant.b_in = autodiff::Detach(weights_.b_in);
  for (size_t l = 0; l < weights_.w.size(); ++l) {
    constant.w.push_back(autodiff::Detach(weights_.w[l]));
    constant.b.push_back(autodiff::Detach(weights_.b[l]));
  }
  return CriticEnsembleForward(constant, states, actions, gamma_features);
}

}  // namespace ctxrl::rl::amago
