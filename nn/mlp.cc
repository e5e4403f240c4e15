#include "nn/mlp.h"

#include <string>

#include "autodiff/ops/activation.h"
#include "base/check.h"

namespace ctxrl::nn {

template <typename T>
autodiff::BasicVar<T> Activate(const autodiff::BasicVar<T>& x, Activation activation) {
  switch (activation) {
    case Activation::kNone:
      return x;
    case Activation::kRelu:
      return autodiff::Relu(x);
    case Activation::kTanh:
      return autodiff::Tanh(x);
    case Activation::kLeakyRelu:
      return autodiff::LeakyRelu(x, 0.01);
  }
  CTXRL_CHECK(false) << "unknown activation " << static_cast<int>(activation);
  return x;
}

template <typename T>
autodiff::BasicVar<T> MlpForward(const autodiff::BasicVar<T>& x,
                                 const std::vector<LinearWeights<T>>& layers, Activation activation,
                                 Activation output_activation) {
  CTXRL_CHECK(!layers.empty()) << "MlpForward with no layers";
  autodiff::BasicVar<T> h = x;
  for (size_t l = 0; l < layers.size(); ++l) {
    h = LinearForward(h, layers[l].weight, layers[l].bias);
    h = Activate(h, l + 1 == layers.size() ? output_activation : activation);
  }
  return h;
}

#define CTXRL_NN_INSTANTIATE_MLP(T)                                                  \
  template autodiff::BasicVar<T> Activate(const autodiff::BasicVar<T>&, Activation); \
  template autodiff::BasicVar<T> MlpForward(                                         \
      const autodiff::BasicVar<T>&, const std::vector<LinearWeights<T>>&, Activation, Activation);
CTXRL_NN_INSTANTIATE_MLP(float)
CTXRL_NN_INSTANTIATE_MLP(double)
#undef CTXRL_NN_INSTANTIATE_MLP

Mlp::Mlp(const std::vector<int64_t>& sizes, Rng& rng, Activation activation,
         Activation output_activation, bool bias)
    : activation_(activation), output_activation_(output_activation) {
  CTXRL_CHECK_GE(sizes.size(), 2u) << "Mlp needs [in, ..., out] sizes";
  layers_.reserve(sizes.size() - 1);
  for (size_t l = 0; l + 1 < sizes.size(); ++l) {
    layers_.emplace_back(sizes[l], sizes[l + 1], bias, rng);
    weights_.push_back({layers_.back().weight(), layers_.back().bias()});
    parameters_.Extend(std::to_string(l), layers_.back().parameters());
  }
}

autodiff::Var Mlp::Forward(const autodiff::Var& x) const {
  return MlpForward(x, weights_, activation_, output_activation_);
}

}  // namespace ctxrl::nn
