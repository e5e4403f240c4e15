// File: nn/gru.h
//
// A multi-layer GRU, as torch.nn.GRU(batch_first=True), for the Amago-style trajectory
// encoder (docs/decisions.md: GRU 2 layers, hidden 256, state zeroed on episode boundaries).
// Per layer and step, gates in PyTorch's order r, z, n stacked in the rows of the weights:
//   r = σ(x·W_irᵀ + b_ir + h·W_hrᵀ + b_hr)
//   z = σ(x·W_izᵀ + b_iz + h·W_hzᵀ + b_hz)
//   n = tanh(x·W_inᵀ + b_in + r ⊙ (h·W_hnᵀ + b_hn))
//   h' = (1 − z) ⊙ n + z ⊙ h
// Initialisation is PyTorch's: U(±1/sqrt(hidden)) for everything.
//
// The hidden state is carried across calls by the caller (pass the returned `h` back in;
// Detach it to truncate back-propagation) and cut per sample at episode starts by a `keep`
// mask [batch, time, 1]: sample b's state of every layer is multiplied by keep[b, t] before
// step t, so keep[b, t] = 0 makes step t the first of a new episode (as AMAGO zeroes the hidden
// state on done) and 1 carries the state. `keep` is a Var, so a traced (compiled) graph reads
// each batch's episode starts rather than freezing those of the trace.
//
//   Gru gru(/*input=*/obs_dim + act_dim + 1, /*hidden=*/256, /*layers=*/2, rng);
//   GruOutput<float> out = GruForward(gru.weights(), x, state, keep);  // x [batch, time, input]
//   state = out.h;                                                     // carried to the next call
#ifndef CTXRL_NN_GRU_H_
#define CTXRL_NN_GRU_H_

#include <cstdint>
#include <vector>

#include "autodiff/var.h"
#include "base/rng.h"
#include "nn/parameter_set.h"
#include "tensor/tensor.h"

namespace ctxrl::nn {

// One layer: w_ih [3·hidden, in], w_hh [3·hidden, hidden], b_ih, b_hh [3·hidden] (either
// bias may be undefined).
template <typename T>
struct GruLayerWeights {
  autodiff::BasicVar<T> w_ih;
  autodiff::BasicVar<T> w_hh;
  autodiff::BasicVar<T> b_ih;
  autodiff::BasicVar<T> b_hh;
};

template <typename T>
struct GruOutput {
  autodiff::BasicVar<T> sequence;        // [batch, time, hidden]: the last layer's h_t
  std::vector<autodiff::BasicVar<T>> h;  // per layer, final h [batch, hidden]
};

// Runs the stack over x [batch, time, in] from `initial` (per layer [batch, hidden]; empty
// or undefined entries mean zeros). `keep`, if defined, is [batch, time, 1] (see the file
// comment; any values act as multipliers). CHECK-fails naming the shapes when they do not fit.
template <typename T>
GruOutput<T> GruForward(const std::vector<GruLayerWeights<T>>& layers,
                        const autodiff::BasicVar<T>& x,
                        const std::vector<autodiff::BasicVar<T>>& initial = {},
                        const autodiff::BasicVar<T>& keep = {});

// The keep mask of a 0/1 reset tensor [batch, time] (reset[b, t] = 1: step t starts an
// episode), as a constant [batch, time, 1].
template <typename T>
autodiff::BasicVar<T> KeepFromReset(const tensor::BasicTensor<T>& reset);

class Gru {
 public:
  // Parameters per layer l in PyTorch's names and order: "weight_ih_l<l>", "weight_hh_l<l>",
  // "bias_ih_l<l>", "bias_hh_l<l>". REQUIRES: input, hidden, layers > 0.
  Gru(int64_t input, int64_t hidden, int layers, Rng& rng);

  // x: [batch, time, input]; state: per layer [batch, hidden] or empty; reset: [batch, time].
  GruOutput<float> Forward(const autodiff::Var& x, const std::vector<autodiff::Var>& state = {},
                           const tensor::Tensor* reset = nullptr) const;
  // One step for acting: x [batch, input]; done [batch] marks samples whose previous step
  // ended an episode (their state is zeroed first). Returns the new per-layer state; the
  // output is its last entry.
  std::vector<autodiff::Var> Step(const autodiff::Var& x, const std::vector<autodiff::Var>& state,
                                  const tensor::Tensor* done = nullptr) const;

  int64_t input_size() const { return input_; }
  int64_t hidden_size() const { return hidden_; }
  int num_layers() const { return static_cast<int>(weights_.size()); }
  const std::vector<GruLayerWeights<float>>& weights() const { return weights_; }
  const ParameterSet& parameters() const { return parameters_; }

 private:
  int64_t input_;
  int64_t hidden_;
  std::vector<GruLayerWeights<float>> weights_;
  ParameterSet parameters_;
};

}  // namespace ctxrl::nn

#endif  // CTXRL_NN_GRU_H_
