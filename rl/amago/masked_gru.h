// File: rl/amago/masked_gru.h
//
// The GRU stack of nn/gru.h run over whole sequences whose episodes may start anywhere inside
// them: keep[b, t] = 0 zeroes sample b's state of every layer before step t (step t is the
// first of an episode, as AMAGO zeroes the hidden state on done), 1 carries it. Unlike
// nn::GruForward's constant reset mask, `keep` is a Var, so a traced (compiled) graph reads
// each batch's episode starts instead of freezing those of the trace; the state is multiplied
// by keep at every step from the second on (the first starts from zero).
//
//   nn::Gru gru(in, 256, 2, rng);                               // the parameters
//   Var seq = MaskedGruForward(gru.weights(), x, keep);         // x [B, T, in], keep [B, T, 1]
#ifndef CTXRL_RL_AMAGO_MASKED_GRU_H_
#define CTXRL_RL_AMAGO_MASKED_GRU_H_

#include <vector>

#include "autodiff/var.h"
#include "nn/gru.h"

namespace ctxrl::rl::amago {

// The last layer's h_t for every step, [B, T, hidden], from a zero state. x: [B, T, in];
// keep: [B, T, 1] of 0/1 (any values are used as multipliers). CHECK-fails naming the shapes
// when they do not fit the layers.
template <typename T>
autodiff::BasicVar<T> MaskedGruForward(const std::vector<nn::GruLayerWeights<T>>& layers,
                                       const autodiff::BasicVar<T>& x,
                                       const autodiff::BasicVar<T>& keep);

}  // namespace ctxrl::rl::amago

#endif  // CTXRL_RL_AMAGO_MASKED_GRU_H_
