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
