// File: autodiff/ops/loss.h
//
// Losses, as compositions of primitives (no backward rules of their own).
#ifndef CTXRL_AUTODIFF_OPS_LOSS_H_
#define CTXRL_AUTODIFF_OPS_LOSS_H_

#include "autodiff/var.h"

namespace ctxrl::autodiff {

// mean((prediction − target)²) over all elements -> a scalar. Shapes must broadcast.
template <typename T>
BasicVar<T> Mse(const BasicVar<T>& prediction, const BasicVar<T>& target);

}  // namespace ctxrl::autodiff

#endif  // CTXRL_AUTODIFF_OPS_LOSS_H_
