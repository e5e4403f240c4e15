// File: autodiff/ops/arithmetic.h
//
// Elementwise arithmetic with NumPy broadcasting, and scalar forms. Shapes that do not
// broadcast CHECK-fail at op construction, naming both shapes.
#ifndef CTXRL_AUTODIFF_OPS_ARITHMETIC_H_
#define CTXRL_AUTODIFF_OPS_ARITHMETIC_H_

#include "autodiff/var.h"

namespace ctxrl::autodiff {

// a + b, a - b, a * b, a / b with broadcasting; result: the broadcast shape.
template <typename T>
BasicVar<T> Add(const BasicVar<T>& a, const BasicVar<T>& b);
template <typename T>
BasicVar<T> Sub(const BasicVar<T>& a, const BasicVar<T>& b);
template <typename T>
BasicVar<T> Mul(const BasicVar<T>& a, const BasicVar<T>& b);
template <typename T>
BasicVar<T> Div(const BasicVar<T>& a, const BasicVar<T>& b);
// min(a, b) elementwise, for a and b of one shape (CHECKed, naming both). Ties share the
// gradient as Max's do: both receive dy.
template <typename T>
BasicVar<T> Minimum(const BasicVar<T>& a, const BasicVar<T>& b);
// -x
template <typename T>
BasicVar<T> Neg(const BasicVar<T>& x);
// x + s and x * s for a constant scalar s.
template <typename T>
BasicVar<T> AddScalar(const BasicVar<T>& x, double s);
template <typename T>
BasicVar<T> MulScalar(const BasicVar<T>& x, double s);

template <typename T>
BasicVar<T> operator+(const BasicVar<T>& a, const BasicVar<T>& b) { return Add(a, b); }
template <typename T>
BasicVar<T> operator-(const BasicVar<T>& a, const BasicVar<T>& b) { return Sub(a, b); }
template <typename T>
BasicVar<T> operator*(const BasicVar<T>& a, const BasicVar<T>& b) { return Mul(a, b); }
template <typename T>
BasicVar<T> operator/(const BasicVar<T>& a, const BasicVar<T>& b) { return Div(a, b); }
template <typename T>
BasicVar<T> operator-(const BasicVar<T>& x) { return Neg(x); }
template <typename T>
BasicVar<T> operator+(const BasicVar<T>& x, double s) { return AddScalar(x, s); }
template <typename T>
BasicVar<T> operator-(const BasicVar<T>& x, double s) { return AddScalar(x, -s); }
template <typename T>
BasicVar<T> operator*(const BasicVar<T>& x, double s) { return MulScalar(x, s); }
template <typename T>
BasicVar<T> operator*(double s, const BasicVar<T>& x) { return MulScalar(x, s); }
// s - x, as a composition
template <typename T>
BasicVar<T> operator-(double s, const BasicVar<T>& x) { return AddScalar(Neg(x), s); }

}  // namespace ctxrl::autodiff

#endif  // CTXRL_AUTODIFF_OPS_ARITHMETIC_H_
