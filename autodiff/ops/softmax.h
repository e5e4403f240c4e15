// File: autodiff/ops/softmax.h
//
// Softmax and log-sum-exp along one axis (SimNorm is a softmax over groups).
#ifndef CTXRL_AUTODIFF_OPS_SOFTMAX_H_
#define CTXRL_AUTODIFF_OPS_SOFTMAX_H_

#include "autodiff/var.h"

namespace ctxrl::autodiff {

// exp(x) / sum(exp(x)) along `axis`, stable; dx = y·(dy − sum(dy·y)).
template <typename T>
BasicVar<T> Softmax(const BasicVar<T>& x, int axis = -1);
// log(sum(exp(x))) along `axis`, stable; dx = dy·softmax(x).
template <typename T>
BasicVar<T> LogSumExp(const BasicVar<T>& x, int axis = -1, bool keep_dims = false);
// x − LogSumExp(x) (a composition).
template <typename T>
BasicVar<T> LogSoftmax(const BasicVar<T>& x, int axis = -1);

}  // namespace ctxrl::autodiff

#endif  // CTXRL_AUTODIFF_OPS_SOFTMAX_H_
