// File: autodiff/ops/activation.h
//
// Elementwise activations. Any shape; the result has x's shape.
#ifndef CTXRL_AUTODIFF_OPS_ACTIVATION_H_
#define CTXRL_AUTODIFF_OPS_ACTIVATION_H_

#include "autodiff/var.h"

namespace ctxrl::autodiff {

// max(x, 0); the gradient at 0 is 0.
template <typename T>
BasicVar<T> Relu(const BasicVar<T>& x);
// x for x > 0, slope·x otherwise (AMAGO's leaky_relu uses slope 0.01).
template <typename T>
BasicVar<T> LeakyRelu(const BasicVar<T>& x, double slope = 0.01);
// tanh(x); backward from the saved output: dx = dy·(1 − y²).
template <typename T>
BasicVar<T> Tanh(const BasicVar<T>& x);
// 1 / (1 + e^−x), evaluated as (1 + tanh(x/2)) / 2 (no overflow); dx = dy·y·(1 − y).
template <typename T>
BasicVar<T> Sigmoid(const BasicVar<T>& x);
// log(1 + e^x), evaluated as max(x, 0) + log1p(e^−|x|); dx = dy·sigmoid(x).
template <typename T>
BasicVar<T> Softplus(const BasicVar<T>& x);

}  // namespace ctxrl::autodiff

#endif  // CTXRL_AUTODIFF_OPS_ACTIVATION_H_
