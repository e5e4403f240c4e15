// File: nn/lstm.h
//
// A multi-layer LSTM, as torch.nn.LSTM(batch_first=True): the context encoder's core (paper
// §4.1; docs/methods.md: LSTM(32, 32), one layer, final h). For each layer and step t, with gates
// in PyTorch's order i, f, g, o stacked in the rows of the weights:
//   [i f g o] = x_t·W_ihᵀ + b_ih + h_{t−1}·W_hhᵀ + b_hh
//   c_t = σ(f)⊙c_{t−1} + σ(i)⊙tanh(g);   h_t = σ(o)⊙tanh(c_t)
// Layer l > 0 takes layer l − 1's h sequence as input. The initial state is zero unless
// given. Initialisation is PyTorch's: every weight and bias U(±1/sqrt(hidden)).
//
// The input projection x·W_ihᵀ + (b_ih + b_hh) of a layer is one GEMM over all steps; the
// time loop (the recurrent product h·W_hhᵀ and the gates' nonlinear part, per step) is one op
// per layer (nn/internal/lstm_layer.h): composed from primitives it was ~14 ops per step and
// the encoder benchmark was overhead-bound. Like every layer in nn/ the arithmetic is a function
// template over the scalar (nn/linear.h explains why), gradient-checked in double.
//
//   Lstm lstm(/*input=*/32, /*hidden=*/32, /*layers=*/1, rng);
//   LstmOutput<float> out = lstm.Forward(tokens);   // tokens [batch, time, 32]
//   Var h = out.h.back();                           // [batch, 32], the last layer's final h
#ifndef CTXRL_NN_LSTM_H_
#define CTXRL_NN_LSTM_H_

#include <cstdint>
#include <vector>

#include "autodiff/var.h"
#include "base/rng.h"
#include "nn/parameter_set.h"

namespace ctxrl::nn {

// One layer's weights. w_ih [4·hidden, in], w_hh [4·hidden, hidden], b_ih and b_hh
// [4·hidden] (either bias may be undefined).
template <typename T>
struct LstmLayerWeights {
  autodiff::BasicVar<T> w_ih;
  autodiff::BasicVar<T> w_hh;
  autodiff::BasicVar<T> b_ih;
  autodiff::BasicVar<T> b_hh;
};

// Per-layer hidden and cell states, each [batch, hidden]. An empty vector (or an undefined
// entry) means zeros.
template <typename T>
struct LstmState {
  std::vector<autodiff::BasicVar<T>> h;
  std::vector<autodiff::BasicVar<T>> c;
};

template <typename T>
struct LstmOutput {
  autodiff::BasicVar<T> sequence;        // [batch, time, hidden]: the last layer's h_t
  std::vector<autodiff::BasicVar<T>> h;  // per layer, final h [batch, hidden]
  std::vector<autodiff::BasicVar<T>> c;  // per layer, final c [batch, hidden]
};

// Runs the stack over x [batch, time, in] (time >= 1) from `initial` (zeros if empty).
// CHECK-fails naming the shapes if x, the weights or the initial state do not fit.
template <typename T>
LstmOutput<T> LstmForward(const std::vector<LstmLayerWeights<T>>& layers,
                          const autodiff::BasicVar<T>& x, const LstmState<T>& initial = {});

class Lstm {
 public:
  // Parameters per layer l, in PyTorch's names and order: "weight_ih_l<l>" [4H, in_l],
  // "weight_hh_l<l>" [4H, H], "bias_ih_l<l>" [4H], "bias_hh_l<l>" [4H], drawn from `rng`.
  // REQUIRES: input, hidden, layers > 0.
  Lstm(int64_t input, int64_t hidden, int layers, Rng& rng);

  // x: [batch, time, input].
  LstmOutput<float> Forward(const autodiff::Var& x, const LstmState<float>& initial = {}) const;
  // The same over a list of per-step inputs, each [batch, input].
  LstmOutput<float> Forward(const std::vector<autodiff::Var>& steps,
                            const LstmState<float>& initial = {}) const;

  int64_t input_size() const { return input_; }
  int64_t hidden_size() const { return hidden_; }
  int num_layers() const { return static_cast<int>(weights_.size()); }
  const std::vector<LstmLayerWeights<float>>& weights() const { return weights_; }
  const ParameterSet& parameters() const { return parameters_; }

 private:
  int64_t input_;
  int64_t hidden_;
  std::vector<LstmLayerWeights<float>> weights_;
  ParameterSet parameters_;
};

// Stacks per-step inputs [batch, features] into [batch, time, features]. REQUIRES: non-empty,
// equal shapes.
template <typename T>
autodiff::BasicVar<T> StackSteps(const std::vector<autodiff::BasicVar<T>>& steps);

}  // namespace ctxrl::nn

#endif  // CTXRL_NN_LSTM_H_
