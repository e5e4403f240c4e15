// File: nn/adam.h
//
// Adam (Kingma & Ba 2015) with bias correction, as torch.optim.Adam, and optionally
// decoupled weight decay (AdamW, Loshchilov & Hutter 2019):
//   m ← β1·m + (1−β1)·g;  v ← β2·v + (1−β2)·g²
//   p ← p·(1 − lr·λ)   (AdamW only)
//   p ← p − lr · (m / (1−β1^t)) / (sqrt(v / (1−β2^t)) + ε)
// A parameter without a gradient (no backward path reached it) is left untouched and its
// step count does not advance, as in PyTorch.
#ifndef CTXRL_NN_ADAM_H_
#define CTXRL_NN_ADAM_H_

#include <cstdint>
#include <vector>

#include "autodiff/var.h"
#include "tensor/tensor.h"

namespace ctxrl::nn {

struct AdamOptions {
  double learning_rate = 3e-4;  // the paper's Table 3 default
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
  // Decoupled weight decay λ (AdamW); 0 gives plain Adam.
  double weight_decay = 0.0;
};

class Adam {
 public:
  // Optimises `parameters` (leaf Vars that require a gradient).
  Adam(std::vector<autodiff::Var> parameters, const AdamOptions& options);

  // One update from the parameters' accumulated gradients.
  void Step();
  // Drops the parameters' gradients (call before the next backward pass).
  void ZeroGrad();

  const AdamOptions& options() const { return options_; }
  void set_learning_rate(double learning_rate) { options_.learning_rate = learning_rate; }

  // Optimizer state, per parameter in construction order (for checkpoints).
  struct State {
    tensor::Tensor m;  // first moment, shaped like the parameter
    tensor::Tensor v;  // second moment
    int64_t step = 0;
  };
  const std::vector<autodiff::Var>& parameters() const { return parameters_; }
  const std::vector<State>& state() const { return state_; }
  std::vector<State>& mutable_state() { return state_; }

 private:
  std::vector<autodiff::Var> parameters_;
  std::vector<State> state_;
  AdamOptions options_;
};

}  // namespace ctxrl::nn

#endif  // CTXRL_NN_ADAM_H_
