#include "tensor/softmax.h"

#include <cmath>

#include "tensor/broadcast.h"
#include "tensor/reduce.h"

namespace ctxrl::tensor {

template <typename T>
BasicTensor<T> LogSumExp(const BasicTensor<T>& x, int axis, bool keep_dims) {
  const int a = x.shape().NormalizeAxis(axis);
  BasicTensor<T> m = MaxAlong(x, a, /*keep_dims=*/true);
  // a row of -inf has max -inf; shift by 0 there so the result is -inf, not NaN
  for (int64_t i = 0; i < m.size(); ++i) {
    if (!std::isfinite(m.data()[i])) m.data()[i] = T(0);
  }
  BasicTensor<T> shifted = BasicTensor<T>::Empty(x.shape());
  BroadcastBinary(x, m, shifted, false,
                  [](const auto& v, const auto& mx) { return (v - mx).exp(); });
  BasicTensor<T> out = SumAlong(shifted, a, /*keep_dims=*/true);
  out.array() = out.array().log() + m.array();
  return keep_dims ? out : out.Reshape(x.shape().WithDim(a, -1));
}

template <typename T>
BasicTensor<T> LogSoftmax(const BasicTensor<T>& x, int axis) {
  BasicTensor<T> lse = LogSumExp(x, axis, /*keep_dims=*/true);
  BasicTensor<T> out = BasicTensor<T>::Empty(x.shape());
  BroadcastBinary(x, lse, out, false, [](const auto& v, const auto& l) { return v - l; });
  return out;
}

template <typename T>
BasicTensor<T> Softmax(const BasicTensor<T>& x, int axis) {
  BasicTensor<T> out = LogSoftmax(x, axis);
  out.array() = out.array().exp();
  return out;
}

#define CTXRL_INSTANTIATE(T)                                               \
  template BasicTensor<T> Softmax<T>(const BasicTensor<T>&, int);          \
  template BasicTensor<T> LogSoftmax<T>(const BasicTensor<T>&, int);       \
  template BasicTensor<T> LogSumExp<T>(const BasicTensor<T>&, int, bool);
CTXRL_INSTANTIATE(float)
CTXRL_INSTANTIATE(double)
#undef CTXRL_INSTANTIATE

}  // namespace ctxrl::tensor
