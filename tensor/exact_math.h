// File: tensor/exact_math.h
//
// Elementwise functions for Eigen expressions whose results are the same bits on every x86-64
// CPU (docs/architecture.md, "Numerics").
//
// Eigen's own `.sqrt()` (with its default EIGEN_FAST_MATH) computes float and double square
// roots from the approximate reciprocal-square-root instructions (vrsqrt14 with AVX-512,
// vrsqrtps with AVX) refined by Newton steps. Those instructions only bound their error: the
// bits they return are the processor's choice, so the same Adam step could round differently on
// an Intel and an AMD CPU. std::sqrt is correctly rounded (IEEE 754) on every CPU, and GCC
// vectorises it (vsqrtps) under -fno-math-errno, which .bazelrc sets.
//
//   p -= lr * m / (v.unaryExpr(tensor::ExactSqrt()) + eps);
#ifndef CTXRL_TENSOR_EXACT_MATH_H_
#define CTXRL_TENSOR_EXACT_MATH_H_

#include <cmath>

namespace ctxrl::tensor {

struct ExactSqrt {
  template <typename T>
  T operator()(T x) const {
    return std::sqrt(x);
  }
};

}  // namespace ctxrl::tensor

#endif  // CTXRL_TENSOR_EXACT_MATH_H_
