#include "autodiff/ops/softmax.h"

#include "autodiff/op.h"
#include "autodiff/ops/arithmetic.h"
#include "tensor/broadcast.h"
#include "tensor/reduce.h"
#include "tensor/softmax.h"

namespace ctxrl::autodiff {
namespace {

using tensor::BasicTensor;

CTXRL_AUTODIFF_OP(kSoftmax, "softmax");
CTXRL_AUTODIFF_OP(kLogSumExp, "logsumexp");

}  // namespace

template <typename T>
BasicVar<T> Softmax(const BasicVar<T>& x, int axis) {
  const int a = x.shape().NormalizeAxis(axis);
  return MakeOp<T>(
      kSoftmax, x.shape(), {x},
      [a](const OpInputs<T>& in, const BasicTensor<T>& y) {
        y.CopyFrom(tensor::Softmax(in.value(0), a));
      },
      [a](const OpInputs<T>&, const BasicTensor<T>& y, const BasicTensor<T>& gy,
          GradSink<T>& sink) {
        if (!sink.needs(0)) return;
        BasicTensor<T> gy_y = BasicTensor<T>::Empty(y.shape());
        gy_y.array() = gy.array() * y.array();
        const BasicTensor<T> dot = tensor::SumAlong(gy_y, a, /*keep_dims=*/true);
        // dx += y·dy − y·dot
        sink.grad(0).array() += gy_y.array();
        tensor::BroadcastBinary(y, dot, sink.grad(0), true,
                                [](const auto& p, const auto& d) { return -p * d; });
      });
}

template <typename T>
BasicVar<T> LogSumExp(const BasicVar<T>& x, int axis, bool keep_dims) {
  const int a = x.shape().NormalizeAxis(axis);
  const tensor::Shape kept = x.shape().WithDim(a, 1);
  return MakeOp<T>(
      kLogSumExp, keep_dims ? kept : x.shape().WithDim(a, -1), {x},
      [a, kept](const OpInputs<T>& in, const BasicTensor<T>& y) {
        y.Reshape(kept).CopyFrom(tensor::LogSumExp(in.value(0), a, /*keep_dims=*/true));
      },
      [kept](const OpInputs<T>& in, const BasicTensor<T>& y, const BasicTensor<T>& gy,
             GradSink<T>& sink) {
        if (!sink.needs(0)) return;
        BasicTensor<T> p = BasicTensor<T>::Empty(in.value(0).shape());
        tensor::BroadcastBinary(in.value(0), y.Reshape(kept), p, false,
                                [](const auto& u, const auto& l) { return (u - l).exp(); });
        tensor::BroadcastBinary(p, gy.Reshape(kept), sink.grad(0), true,
                                [](const auto& s, const auto& g) { return s * g; });
      });
}

template <typename T>
BasicVar<T> LogSoftmax(const BasicVar<T>& x, int axis) {
  return Sub(x, LogSumExp(x, axis, /*keep_dims=*/true));
}

#define CTXRL_INSTANTIATE(T)                                          \
  template BasicVar<T> Softmax<T>(const BasicVar<T>&, int);           \
  template BasicVar<T> LogSumExp<T>(const BasicVar<T>&, int, bool);   \
  template BasicVar<T> LogSoftmax<T>(const BasicVar<T>&, int);
CTXRL_INSTANTIATE(float)
CTXRL_INSTANTIATE(double)
#undef CTXRL_INSTANTIATE

}  // namespace ctxrl::autodiff
