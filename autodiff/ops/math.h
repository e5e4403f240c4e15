// File: autodiff/ops/math.h
//
// Elementwise math functions. Any shape; the result has x's shape.
#ifndef CTXRL_AUTODIFF_OPS_MATH_H_
#define CTXRL_AUTODIFF_OPS_MATH_H_

#include "autodiff/var.h"

namespace ctxrl::autodiff {

template <typename T>
BasicVar<T> Exp(const BasicVar<T>& x);  // dx = dy·y
template <typename T>
BasicVar<T> Log(const BasicVar<T>& x);  // dx = dy / x
template <typename T>
BasicVar<T> Square(const BasicVar<T>& x);  // dx = 2·x·dy
template <typename T>
BasicVar<T> Sqrt(const BasicVar<T>& x);  // dx = dy / (2·y)
// |x|; the gradient at 0 is 0.
template <typename T>
BasicVar<T> Abs(const BasicVar<T>& x);
// min(max(x, lo), hi); the gradient passes where lo <= x <= hi. REQUIRES: lo <= hi.
template <typename T>
BasicVar<T> Clamp(const BasicVar<T>& x, double lo, double hi);
// x^p for a constant exponent; dx = dy·p·x^(p−1).
template <typename T>
BasicVar<T> Pow(const BasicVar<T>& x, double p);

}  // namespace ctxrl::autodiff

#endif  // CTXRL_AUTODIFF_OPS_MATH_H_
