// File: autodiff/ops/reduce.h
//
// Sums, means, maxima and minima over all elements or along one axis.
#ifndef CTXRL_AUTODIFF_OPS_REDUCE_H_
#define CTXRL_AUTODIFF_OPS_REDUCE_H_

#include "autodiff/var.h"

namespace ctxrl::autodiff {

// Sum of all elements -> shape [] (a scalar).
template <typename T>
BasicVar<T> Sum(const BasicVar<T>& x);
// Sum along `axis` (negative counts from the end); the axis is kept as 1 or removed.
template <typename T>
BasicVar<T> Sum(const BasicVar<T>& x, int axis, bool keep_dims = false);
// Max along `axis`. Ties share the gradient: every maximal element receives dy.
template <typename T>
BasicVar<T> Max(const BasicVar<T>& x, int axis, bool keep_dims = false);

// Compositions of the above (no backward of their own).
template <typename T>
BasicVar<T> Mean(const BasicVar<T>& x);
template <typename T>
BasicVar<T> Mean(const BasicVar<T>& x, int axis, bool keep_dims = false);
// Min along `axis`, as -Max(-x) (ties share the gradient likewise).
template <typename T>
BasicVar<T> Min(const BasicVar<T>& x, int axis, bool keep_dims = false);

}  // namespace ctxrl::autodiff

#endif  // CTXRL_AUTODIFF_OPS_REDUCE_H_
