// File: nn/polyak.h
//
// Target-network updates: soft (Polyak) averaging and hard copies, over two ParameterSets
// that describe the same architecture (same names, in the same order, with the same shapes).
// Values are written in place; no graph is recorded and gradients are untouched.
#ifndef CTXRL_NN_POLYAK_H_
#define CTXRL_NN_POLYAK_H_

#include "nn/parameter_set.h"

namespace ctxrl::nn {

// target ← tau·online + (1 − tau)·target for every parameter (SAC's soft update, τ = 0.005).
// REQUIRES: 0 <= tau <= 1; the sets match entry by entry in name and shape (CHECK-fails
// naming the first mismatch).
void PolyakUpdate(const ParameterSet& online, const ParameterSet& target, double tau);

// to ← from, value by value (a hard target update). REQUIRES: as for PolyakUpdate.
void CopyParameters(const ParameterSet& from, const ParameterSet& to);

}  // namespace ctxrl::nn

#endif  // CTXRL_NN_POLYAK_H_
