// File: tensor/reduce.h
//
// Reductions along one axis (or all), keeping the reduced axis as size 1 when asked.
#ifndef CTXRL_TENSOR_REDUCE_H_
#define CTXRL_TENSOR_REDUCE_H_

#include "tensor/tensor.h"

namespace ctxrl::tensor {

// Sum of all elements, as a rank-0 tensor.
template <typename T>
BasicTensor<T> SumAll(const BasicTensor<T>& x);

// MaxAlong into `out`, which holds x's shape with `axis` reduced (kept as 1 or dropped).
template <typename T>
void MaxAlongInto(const BasicTensor<T>& x, int axis, const BasicTensor<T>& out);

// The adjoint of MaxAlong: target (+ when `accumulate`)= dy broadcast along `axis` where x
// equals its maximum y (ties all receive dy), 0 elsewhere. y, dy: as MaxAlongInto's out.
template <typename T>
void MaxAlongAdjoint(const BasicTensor<T>& x, int axis, const BasicTensor<T>& y,
                     const BasicTensor<T>& dy, const BasicTensor<T>& target, bool accumulate);

// Sum / max along `axis` (negative counts from the end). Result shape: x's with `axis` set to
// 1 (keep_dims) or removed.
template <typename T>
BasicTensor<T> SumAlong(const BasicTensor<T>& x, int axis, bool keep_dims);
template <typename T>
BasicTensor<T> MaxAlong(const BasicTensor<T>& x, int axis, bool keep_dims);

// x viewed as [outer, axis, inner] around `axis`.
struct AxisSplit {
  int64_t outer = 1, size = 1, inner = 1;
};
AxisSplit SplitAroundAxis(const Shape& shape, int axis);

}  // namespace ctxrl::tensor

#endif  // CTXRL_TENSOR_REDUCE_H_
