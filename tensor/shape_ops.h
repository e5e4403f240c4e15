// File: tensor/shape_ops.h
//
// Copies that rearrange elements: concatenation, slicing, gathering rows along an axis and
// its adjoint (scatter-add), and axis permutation. All results are contiguous.
#ifndef CTXRL_TENSOR_SHAPE_OPS_H_
#define CTXRL_TENSOR_SHAPE_OPS_H_

#include <vector>

#include "absl/types/span.h"
#include "tensor/tensor.h"

namespace ctxrl::tensor {

// Concatenation along `axis`. REQUIRES: a non-empty list whose shapes agree except on `axis`
// (CHECK-fails naming the first mismatching pair).
template <typename T>
BasicTensor<T> Concat(absl::Span<const BasicTensor<T>> parts, int axis);

// target = the elements [start, start + target's extent) of `source` along `axis` (Slice into
// an existing tensor), or target += them when `accumulate`. REQUIRES: shapes agree elsewhere.
template <typename T>
void SliceInto(const BasicTensor<T>& source, int axis, int64_t start, const BasicTensor<T>& target,
               bool accumulate);

// The elements [start, start + source's extent) of `target` along `axis` = source (the
// writing inverse of Slice; SliceAdd adds instead). REQUIRES: shapes agree elsewhere.
template <typename T>
void CopyIntoSlice(const BasicTensor<T>& source, int axis, int64_t start,
                   const BasicTensor<T>& target);

// Elements [start, start + length) along `axis`. REQUIRES: in range.
template <typename T>
BasicTensor<T> Slice(const BasicTensor<T>& x, int axis, int64_t start, int64_t length);
// target's [start, start + length) along `axis` += source (the adjoint of Slice).
template <typename T>
void SliceAdd(const BasicTensor<T>& source, int axis, int64_t start, const BasicTensor<T>& target);

// out[..., i, ...] = x[..., indices[i], ...] along `axis`; out's axis has indices.size().
// REQUIRES: every index in [0, x.dim(axis)).
template <typename T>
BasicTensor<T> IndexSelect(const BasicTensor<T>& x, int axis, absl::Span<const int64_t> indices);
// target[..., indices[i], ...] += source[..., i, ...] (the adjoint of IndexSelect; repeated
// indices accumulate).
template <typename T>
void IndexAdd(const BasicTensor<T>& source, int axis, absl::Span<const int64_t> indices,
              const BasicTensor<T>& target);

// The shape with dim(i) = shape.dim(permutation[i]). CHECK-fails unless `permutation` is a
// permutation of 0..rank-1.
Shape PermutedShape(const Shape& shape, absl::Span<const int> permutation);
// out.dim(i) = x.dim(permutation[i]). REQUIRES: a permutation of 0..rank-1.
template <typename T>
BasicTensor<T> Permute(const BasicTensor<T>& x, absl::Span<const int> permutation);
// The same into `out`, which must have the permuted shape (CHECK-fails naming both shapes) and
// not alias x.
template <typename T>
void PermuteInto(const BasicTensor<T>& x, absl::Span<const int> permutation,
                 const BasicTensor<T>& out);
// The permutation that undoes `permutation`.
std::vector<int> InversePermutation(absl::Span<const int> permutation);

}  // namespace ctxrl::tensor

#endif  // CTXRL_TENSOR_SHAPE_OPS_H_
