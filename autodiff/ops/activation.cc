#include "autodiff/ops/activation.h"

#include "autodiff/ops/internal/unary.h"

namespace ctxrl::autodiff {
namespace {

CTXRL_AUTODIFF_ELEMENTWISE_OP(kRelu, "relu");
CTXRL_AUTODIFF_ELEMENTWISE_OP(kLeakyRelu, "leaky_relu");
CTXRL_AUTODIFF_ELEMENTWISE_OP(kTanh, "tanh");
CTXRL_AUTODIFF_ELEMENTWISE_OP(kSigmoid, "sigmoid");
CTXRL_AUTODIFF_ELEMENTWISE_OP(kSoftplus, "softplus");

}  // namespace

template <typename T>
BasicVar<T> Relu(const BasicVar<T>& x) {
  return internal::UnaryOp<T>(
      kRelu, x, [](const auto& u) { return u.max(T(0)); },
      [](const auto&, const auto& y, const auto& g) { return (y > T(0)).select(g, T(0)); });
}

template <typename T>
BasicVar<T> LeakyRelu(const BasicVar<T>& x, double slope) {
  const T s = static_cast<T>(slope);
  return internal::UnaryOp<T>(
      kLeakyRelu, x, [s](const auto& u) { return (u > T(0)).select(u, u * s); },
      [s](const auto& u, const auto&, const auto& g) { return (u > T(0)).select(g, g * s); });
}

template <typename T>
BasicVar<T> Tanh(const BasicVar<T>& x) {
  return internal::UnaryOp<T>(
      kTanh, x, [](const auto& u) { return u.tanh(); },
      [](const auto&, const auto& y, const auto& g) { return g * (T(1) - y.square()); });
}

template <typename T>
BasicVar<T> Sigmoid(const BasicVar<T>& x) {
  return internal::UnaryOp<T>(
      kSigmoid, x, [](const auto& u) { return T(0.5) * (u * T(0.5)).tanh() + T(0.5); },
      [](const auto&, const auto& y, const auto& g) { return g * y * (T(1) - y); });
}

template <typename T>
BasicVar<T> Softplus(const BasicVar<T>& x) {
  return internal::UnaryOp<T>(
      kSoftplus, x, [](const auto& u) { return u.max(T(0)) + (-u.abs()).exp().log1p(); },
      [](const auto& u, const auto&, const auto& g) {
        return g * (T(0.5) * (u * T(0.5)).tanh() + T(0.5));
      });
}

#define CTXRL_INSTANTIATE(T)                                   \
  template BasicVar<T> Relu<T>(const BasicVar<T>&);            \
  template BasicVar<T> LeakyRelu<T>(const BasicVar<T>&, double); \
  template BasicVar<T> Tanh<T>(const BasicVar<T>&);            \
  template BasicVar<T> Sigmoid<T>(const BasicVar<T>&);         \
  template BasicVar<T> Softplus<T>(const BasicVar<T>&);
CTXRL_INSTANTIATE(float)
CTXRL_INSTANTIATE(double)
#undef CTXRL_INSTANTIATE

}  // namespace ctxrl::autodiff
