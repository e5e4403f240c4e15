// File: nn/internal/lstm_cell.h
//
// A fused LSTM cell for nn/lstm.cc. The composed cell (split, three sigmoids, two tanhs,
// three products, a sum: ~14 ops per step, each allocating and walking [batch, hidden]) made
// the encoder benchmark overhead-bound; this op does the whole nonlinear part of one step in
// one vectorised pass forward and one backward, reading the step's input projection in place.
// Its gradient is checked through LstmForward in nn/lstm_test.cc.
#ifndef CTXRL_NN_INTERNAL_LSTM_CELL_H_
#define CTXRL_NN_INTERNAL_LSTM_CELL_H_

#include <cstdint>

#include "autodiff/var.h"

namespace ctxrl::nn::internal {

// One step: with a = projected[:, t, :] + recurrent (gates i, f, g, o, each `hidden` wide),
//   c = σ(a_f)⊙c_prev + σ(a_i)⊙tanh(a_g),  h = σ(a_o)⊙tanh(c).
// projected: [batch, time, 4·hidden]; recurrent: [batch, 4·hidden] or undefined (zero);
// c_prev: [batch, hidden] or undefined (zero). Returns the state [2, batch, hidden]: h, then c.
template <typename T>
autodiff::BasicVar<T> LstmCell(const autodiff::BasicVar<T>& projected, int64_t t,
                               const autodiff::BasicVar<T>& recurrent,
                               const autodiff::BasicVar<T>& c_prev);

// state[index] as a [batch, hidden] view (no copy): 0 is h, 1 is c.
template <typename T>
autodiff::BasicVar<T> StatePart(const autodiff::BasicVar<T>& state, int index);

}  // namespace ctxrl::nn::internal

#endif  // CTXRL_NN_INTERNAL_LSTM_CELL_H_
