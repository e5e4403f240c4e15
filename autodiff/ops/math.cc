#include "autodiff/ops/math.h"

#include "autodiff/ops/internal/unary.h"
#include "base/check.h"
#include "tensor/exact_math.h"

namespace ctxrl::autodiff {
namespace {

CTXRL_AUTODIFF_ELEMENTWISE_OP(kExp, "exp");
CTXRL_AUTODIFF_ELEMENTWISE_OP(kLog, "log");
CTXRL_AUTODIFF_ELEMENTWISE_OP(kSquare, "square");
CTXRL_AUTODIFF_ELEMENTWISE_OP(kSqrt, "sqrt");
CTXRL_AUTODIFF_ELEMENTWISE_OP(kAbs, "abs");
CTXRL_AUTODIFF_ELEMENTWISE_OP(kClamp, "clamp");
CTXRL_AUTODIFF_ELEMENTWISE_OP(kPow, "pow");

}  // namespace

template <typename T>
BasicVar<T> Exp(const BasicVar<T>& x) {
  return internal::UnaryOp<T>(
      kExp, x, [](const auto& u) { return u.exp(); },
      [](const auto&, const auto& y, const auto& g) { return g * y; });
}

template <typename T>
BasicVar<T> Log(const BasicVar<T>& x) {
  return internal::UnaryOp<T>(
      kLog, x, [](const auto& u) { return u.log(); },
      [](const auto& u, const auto&, const auto& g) { return g / u; });
}

template <typename T>
BasicVar<T> Square(const BasicVar<T>& x) {
  return internal::UnaryOp<T>(
      kSquare, x, [](const auto& u) { return u.square(); },
      [](const auto& u, const auto&, const auto& g) { return T(2) * u * g; });
}

template <typename T>
BasicVar<T> Sqrt(const BasicVar<T>& x) {
  return internal::UnaryOp<T>(
      kSqrt, x, [](const auto& u) { return u.unaryExpr(tensor::ExactSqrt()); },
      [](const auto&, const auto& y, const auto& g) { return g * T(0.5) / y; });
}

template <typename T>
BasicVar<T> Abs(const BasicVar<T>& x) {
  return internal::UnaryOp<T>(
      kAbs, x, [](const auto& u) { return u.abs(); },
      [](const auto& u, const auto&, const auto& g) { return g * u.sign(); });
}

template <typename T>
BasicVar<T> Clamp(const BasicVar<T>& x, double lo, double hi) {
  CTXRL_CHECK_LE(lo, hi) << "Clamp bounds";
  const T l = static_cast<T>(lo), h = static_cast<T>(hi);
  return internal::UnaryOp<T>(
      kClamp, x, [l, h](const auto& u) { return u.max(l).min(h); },
      [l, h](const auto& u, const auto&, const auto& g) {
        return (u >= l && u <= h).select(g, T(0));
      });
}

template <typename T>
BasicVar<T> Pow(const BasicVar<T>& x, double p) {
  const T e = static_cast<T>(p);
  return internal::UnaryOp<T>(
      kPow, x, [e](const auto& u) { return u.pow(e); },
      [e](const auto& u, const auto&, const auto& g) { return g * e * u.pow(e - T(1)); });
}

#define CTXRL_INSTANTIATE(T)                                         \
  template BasicVar<T> Exp<T>(const BasicVar<T>&);                   \
  template BasicVar<T> Log<T>(const BasicVar<T>&);                   \
  template BasicVar<T> Square<T>(const BasicVar<T>&);                \
  template BasicVar<T> Sqrt<T>(const BasicVar<T>&);                  \
  template BasicVar<T> Abs<T>(const BasicVar<T>&);                   \
  template BasicVar<T> Clamp<T>(const BasicVar<T>&, double, double); \
  template BasicVar<T> Pow<T>(const BasicVar<T>&, double);
CTXRL_INSTANTIATE(float)
CTXRL_INSTANTIATE(double)
#undef CTXRL_INSTANTIATE

}  // namespace ctxrl::autodiff
