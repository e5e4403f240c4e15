#include "nn/dropout.h"

#include "autodiff/ops/arithmetic.h"
#include "base/check.h"
#include "tensor/random.h"

namespace ctxrl::nn {

template <typename T>
autodiff::BasicVar<T> DropoutForward(const autodiff::BasicVar<T>& x, double p, Rng& rng) {
  CTXRL_CHECK(p >= 0.0 && p <= 1.0) << "dropout probability " << p;
  if (p == 0.0) return x;
  if (p == 1.0) return x * 0.0;
  tensor::BasicTensor<T> mask = tensor::BasicTensor<T>::Empty(x.shape());
  tensor::FillBernoulli(mask, rng, 1.0 - p);
  mask.array() *= static_cast<T>(1.0 / (1.0 - p));
  return x * autodiff::BasicVar<T>::Constant(mask);
}

template autodiff::BasicVar<float> DropoutForward(const autodiff::BasicVar<float>&, double, Rng&);
template autodiff::BasicVar<double> DropoutForward(const autodiff::BasicVar<double>&, double, Rng&);

Dropout::Dropout(double p) : p_(p) {
  CTXRL_CHECK(p >= 0.0 && p <= 1.0) << "dropout probability " << p;
}

autodiff::Var Dropout::Forward(const autodiff::Var& x, bool training, Rng& rng) const {
  return training ? DropoutForward(x, p_, rng) : x;
}

}  // namespace ctxrl::nn
