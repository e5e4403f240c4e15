// File: autodiff/ops/shape.h
//
// Ops that move elements around: reshape (a view), concat, slice/split, index-select
// (gather), permute/transpose, broadcast, and where (select by a constant mask).
#ifndef CTXRL_AUTODIFF_OPS_SHAPE_H_
#define CTXRL_AUTODIFF_OPS_SHAPE_H_

#include <cstdint>
#include <vector>

#include "autodiff/var.h"

namespace ctxrl::autodiff {

// Same elements, another shape (a view of the same buffer). REQUIRES: same element count.
template <typename T>
BasicVar<T> Reshape(const BasicVar<T>& x, const tensor::Shape& shape);
// Concatenation along `axis`; shapes must agree elsewhere (CHECK-fails naming them).
template <typename T>
BasicVar<T> Concat(const std::vector<BasicVar<T>>& parts, int axis);
// Elements [start, start + length) along `axis` (a copy; may read non-contiguously).
template <typename T>
BasicVar<T> Slice(const BasicVar<T>& x, int axis, int64_t start, int64_t length);
// Consecutive slices of the given sizes along `axis` (a composition of Slice).
template <typename T>
std::vector<BasicVar<T>> Split(const BasicVar<T>& x, int axis, const std::vector<int64_t>& sizes);
// out[..., i, ...] = x[..., indices[i], ...]; repeated indices accumulate their gradients.
template <typename T>
BasicVar<T> IndexSelect(const BasicVar<T>& x, int axis, std::vector<int64_t> indices);
// Axis permutation: out.dim(i) = x.dim(permutation[i]).
template <typename T>
BasicVar<T> Permute(const BasicVar<T>& x, std::vector<int> permutation);
// Swaps the last two axes (a composition of Permute).
template <typename T>
BasicVar<T> Transpose(const BasicVar<T>& x);
// x broadcast (copied) to `shape`; the gradient sums back.
template <typename T>
BasicVar<T> BroadcastTo(const BasicVar<T>& x, const tensor::Shape& shape);
// condition ? a : b elementwise, for a constant 0/1 mask. REQUIRES: equal shapes.
template <typename T>
BasicVar<T> Where(const tensor::BasicTensor<T>& condition, const BasicVar<T>& a,
                  const BasicVar<T>& b);

}  // namespace ctxrl::autodiff

#endif  // CTXRL_AUTODIFF_OPS_SHAPE_H_
