// File: nn/internal/lstm_layer.h
//
// One LSTM layer's whole time loop as one op, for nn/lstm.cc. Per step the layer is one small
// recurrent GEMM and the gates' nonlinear part; as separate ops per step (a product, a fused
// cell, two state views, a final concat) the encoder benchmark spent ~35 % of its time outside
// the arithmetic: per-op bookkeeping, zero-filled gradient slices, and 25 weight-gradient
// products. Here the loop runs in place over time-major buffers:
//   forward: gates_t = projected_t + h_{t−1}·W_hhᵀ is one GEMM accumulating onto the step's
//     input projection; the activations and c_t, h_t follow in one pass;
//   backward: each step writes its gate gradients straight into the projection's gradient
//     (every element once), and dW_hh is one product over all steps after the loop.
// The batch's rows are independent through time, so with several GEMM threads each runs the
// whole loop on its share of them (tensor::ParallelOnGemmThreads).
#ifndef CTXRL_NN_INTERNAL_LSTM_LAYER_H_
#define CTXRL_NN_INTERNAL_LSTM_LAYER_H_

#include "autodiff/var.h"

namespace ctxrl::nn::internal {

// With a_t = projected[t] + h_{t−1}·w_hhᵀ (gates i, f, g, o, each `hidden` wide, in that order)
//   c_t = σ(a_f)⊙c_{t−1} + σ(a_i)⊙tanh(a_g),  h_t = σ(a_o)⊙tanh(c_t),
// from h_{−1} = h0 and c_{−1} = c0 (zeros when undefined).
// projected: [time, batch, 4·hidden] (time-major); w_hh: [4·hidden, hidden]; h0, c0:
// [batch, hidden] or undefined. Returns [time + 1, batch, hidden]: h_0 … h_{T−1}, then c_{T−1}.
// Gradients reach all four inputs. CHECK-fails naming the shapes.
template <typename T>
autodiff::BasicVar<T> LstmLayer(const autodiff::BasicVar<T>& projected,
                                const autodiff::BasicVar<T>& w_hh, const autodiff::BasicVar<T>& h0,
                                const autodiff::BasicVar<T>& c0);

}  // namespace ctxrl::nn::internal

#endif  // CTXRL_NN_INTERNAL_LSTM_LAYER_H_
