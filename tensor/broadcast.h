// File: tensor/broadcast.h
//
// NumPy-style broadcasting for elementwise kernels, and its adjoint (summing a broadcast
// result back to an operand's shape). Both collapse adjacent dimensions that are laid out
// alike, so `[240, 256] + [256]` runs as 240 contiguous rows and equal shapes as one flat
// pass; rows are Eigen array expressions, so the arithmetic is vectorised.
#ifndef CTXRL_TENSOR_BROADCAST_H_
#define CTXRL_TENSOR_BROADCAST_H_

#include <array>
#include <cstdint>

#include "base/check.h"
#include "tensor/tensor.h"

namespace ctxrl::tensor {

// How to walk `out` while reading two broadcast operands: up to four collapsed dimensions,
// with each operand's stride per dimension (0 where it is broadcast).
struct BroadcastPlan {
  int rank = 0;
  std::array<int64_t, kMaxRank> dims{};
  std::array<int64_t, kMaxRank> a_strides{};
  std::array<int64_t, kMaxRank> b_strides{};
};

// REQUIRES: a and b each broadcast to `out` (CHECK-fails naming the three shapes otherwise).
BroadcastPlan MakeBroadcastPlan(const Shape& a, const Shape& b, const Shape& out);

// The broadcast shape of a and b; CHECK-fails naming both (and `op`) if incompatible.
Shape BroadcastShapeOrDie(const Shape& a, const Shape& b, const char* op);

// out = f(a, b) elementwise with broadcasting (or out += f(a, b) when `accumulate`).
// `f` takes two Eigen array expressions (a mapped row, or a constant row for a broadcast
// scalar) and returns an array expression: `[](const auto& x, const auto& y) { return x * y; }`.
template <typename T, typename F>
void BroadcastBinary(const BasicTensor<T>& a, const BasicTensor<T>& b, const BasicTensor<T>& out,
                     bool accumulate, F f) {
  using Array = Eigen::Array<T, Eigen::Dynamic, 1>;
  using Map = Eigen::Map<const Array>;
  using OutMap = Eigen::Map<Array>;
  const BroadcastPlan plan = MakeBroadcastPlan(a.shape(), b.shape(), out.shape());
  const int r = plan.rank;
  const int64_t n = plan.dims[static_cast<size_t>(r - 1)];
  const int64_t sa = plan.a_strides[static_cast<size_t>(r - 1)];
  const int64_t sb = plan.b_strides[static_cast<size_t>(r - 1)];
  const T* pa = a.data();
  const T* pb = b.data();
  T* po = out.data();
  // outer index space, padded to three loops
  std::array<int64_t, 3> od{1, 1, 1}, oa{0, 0, 0}, ob{0, 0, 0};
  for (int i = 0; i < r - 1; ++i) {
    const size_t k = static_cast<size_t>(3 - (r - 1) + i);
    od[k] = plan.dims[static_cast<size_t>(i)];
    oa[k] = plan.a_strides[static_cast<size_t>(i)];
    ob[k] = plan.b_strides[static_cast<size_t>(i)];
  }
  auto row = [&](const T* ra, const T* rb, T* ro) {
    OutMap o(ro, n);
    auto compute = [&](const auto& x, const auto& y) {
      if (accumulate) {
        o += f(x, y);
      } else {
        o = f(x, y);
      }
    };
    if (sa != 0 && sb != 0) {
      compute(Map(ra, n), Map(rb, n));
    } else if (sa != 0) {
      compute(Map(ra, n), Array::Constant(n, *rb));
    } else if (sb != 0) {
      compute(Array::Constant(n, *ra), Map(rb, n));
    } else {
      compute(Array::Constant(n, *ra), Array::Constant(n, *rb));
    }
  };
  for (int64_t i0 = 0; i0 < od[0]; ++i0) {
    for (int64_t i1 = 0; i1 < od[1]; ++i1) {
      for (int64_t i2 = 0; i2 < od[2]; ++i2) {
        const int64_t out_row = (i0 * od[1] + i1) * od[2] + i2;
        row(pa + i0 * oa[0] + i1 * oa[1] + i2 * oa[2], pb + i0 * ob[0] + i1 * ob[1] + i2 * ob[2],
            po + out_row * n);
      }
    }
  }
}

// target (+)= the sum of `source` over the dimensions in which target is broadcast: the
// adjoint of broadcasting target to source's shape, used by every backward that broadcasts.
// REQUIRES: target's shape broadcasts to source's shape.
// `scale` multiplies the sums (−1 for the adjoint of a subtraction).
template <typename T>
void SumToShape(const BasicTensor<T>& source, const BasicTensor<T>& target, bool accumulate,
                T scale = T(1));

// A tensor of `shape` holding the sum of `source` over the broadcast dimensions.
template <typename T>
BasicTensor<T> SumToShape(const BasicTensor<T>& source, const Shape& shape);

// `source` broadcast (copied) to `shape`.
template <typename T>
BasicTensor<T> BroadcastTo(const BasicTensor<T>& source, const Shape& shape);

}  // namespace ctxrl::tensor

#endif  // CTXRL_TENSOR_BROADCAST_H_
