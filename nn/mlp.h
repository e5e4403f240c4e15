// File: nn/mlp.h
//
// Multi-layer perceptrons: Linear layers with an activation between them, as CleanRL's
// `nn.Sequential(Linear, ReLU, Linear, ReLU, Linear)`. The SAC actor and critic trunks, the
// forward dynamics model and the hypernetwork (z → 64 → 64 → N) are all Mlps.
//
//   Mlp q({obs_dim + act_dim, 256, 256, 1}, rng);                  // ReLU between, none at the end
//   Mlp trunk({in, 256, 256}, rng, Activation::kRelu, Activation::kRelu);
//   Var y = q.Forward(x);                                          // [batch, in] -> [batch, 1]
#ifndef CTXRL_NN_MLP_H_
#define CTXRL_NN_MLP_H_

#include <cstdint>
#include <vector>

#include "autodiff/var.h"
#include "base/rng.h"
#include "nn/linear.h"
#include "nn/parameter_set.h"

namespace ctxrl::nn {

enum class Activation {
  kNone,       // identity
  kRelu,       // max(x, 0)
  kTanh,       // tanh(x)
  kLeakyRelu,  // slope 0.01 for x < 0 (torch's and AMAGO's default)
};

// The activation applied elementwise; any shape.
template <typename T>
autodiff::BasicVar<T> Activate(const autodiff::BasicVar<T>& x, Activation activation);

// One Linear layer's weights, for the templated forward functions: weight [out, in], bias
// [out] or undefined.
template <typename T>
struct LinearWeights {
  autodiff::BasicVar<T> weight;
  autodiff::BasicVar<T> bias;
};

// Layer l: h ← act_l(LinearForward(h, W_l, b_l)), with act_l = `activation` for every layer
// but the last, which uses `output_activation`. x: [..., in] -> [..., out].
// REQUIRES: layers non-empty, consecutive shapes chain (CHECK-fails naming them).
template <typename T>
autodiff::BasicVar<T> MlpForward(const autodiff::BasicVar<T>& x,
                                 const std::vector<LinearWeights<T>>& layers, Activation activation,
                                 Activation output_activation);

class Mlp {
 public:
  // sizes = [in, hidden..., out] (at least two entries, all > 0): sizes.size() − 1 Linear
  // layers, initialised in order from `rng`, parameters "0.weight", "0.bias", "1.weight", …
  Mlp(const std::vector<int64_t>& sizes, Rng& rng, Activation activation = Activation::kRelu,
      Activation output_activation = Activation::kNone, bool bias = true);

  // x: [..., sizes.front()] -> [..., sizes.back()].
  autodiff::Var Forward(const autodiff::Var& x) const;

  int64_t in_features() const { return layers_.front().in_features(); }
  int64_t out_features() const { return layers_.back().out_features(); }
  const std::vector<Linear>& layers() const { return layers_; }
  Activation activation() const { return activation_; }
  Activation output_activation() const { return output_activation_; }
  const ParameterSet& parameters() const { return parameters_; }

 private:
  std::vector<Linear> layers_;
  std::vector<LinearWeights<float>> weights_;
  Activation activation_;
  Activation output_activation_;
  ParameterSet parameters_;
};

}  // namespace ctxrl::nn

#endif  // CTXRL_NN_MLP_H_
