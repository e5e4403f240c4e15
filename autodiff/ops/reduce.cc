#include "autodiff/ops/reduce.h"

#include "autodiff/op.h"
#include "autodiff/ops/arithmetic.h"
#include "tensor/broadcast.h"
#include "tensor/reduce.h"

namespace ctxrl::autodiff {
namespace {

using tensor::BasicTensor;

CTXRL_AUTODIFF_OP(kSum, "sum");
CTXRL_AUTODIFF_OP(kSumAlong, "sum_along");
CTXRL_AUTODIFF_OP(kMaxAlong, "max_along");

// dx += dy broadcast back over the reduced axis (dy viewed with the axis kept as 1)
template <typename T>
void AccumulateBroadcast(const BasicTensor<T>& gx, const BasicTensor<T>& gy_kept) {
  tensor::BroadcastBinary(gy_kept, gy_kept, gx, /*accumulate=*/true,
                          [](const auto& g, const auto&) { return g; });
}

}  // namespace

template <typename T>
BasicVar<T> Sum(const BasicVar<T>& x) {
  return MakeOp<T>(
      kSum, tensor::Shape(), {x},
      [](const OpInputs<T>& in, const BasicTensor<T>& y) {
        y.data()[0] = in.value(0).array().sum();
      },
      [](const OpInputs<T>&, const BasicTensor<T>&, const BasicTensor<T>& gy, GradSink<T>& sink) {
        if (sink.needs(0)) sink.grad(0).array() += gy.data()[0];
      });
}

template <typename T>
BasicVar<T> Sum(const BasicVar<T>& x, int axis, bool keep_dims) {
  const int a = x.shape().NormalizeAxis(axis);
  const tensor::Shape kept = x.shape().WithDim(a, 1);
  return MakeOp<T>(
      kSumAlong, keep_dims ? kept : x.shape().WithDim(a, -1), {x},
      [kept](const OpInputs<T>& in, const BasicTensor<T>& y) {
        tensor::SumToShape(in.value(0), y.Reshape(kept), /*accumulate=*/false);
      },
      [kept](const OpInputs<T>&, const BasicTensor<T>&, const BasicTensor<T>& gy,
             GradSink<T>& sink) {
        if (sink.needs(0)) AccumulateBroadcast(sink.grad(0), gy.Reshape(kept));
      });
}

template <typename T>
BasicVar<T> Max(const BasicVar<T>& x, int axis, bool keep_dims) {
  const int a = x.shape().NormalizeAxis(axis);
  const tensor::Shape kept = x.shape().WithDim(a, 1);
  return MakeOp<T>(
      kMaxAlong, keep_dims ? kept : x.shape().WithDim(a, -1), {x},
      [a](const OpInputs<T>& in, const BasicTensor<T>& y) {
        tensor::MaxAlongInto(in.value(0), a, y);
      },
      [a](const OpInputs<T>& in, const BasicTensor<T>& y, const BasicTensor<T>& gy,
          GradSink<T>& sink) {
        if (!sink.needs(0)) return;
        // dy reaches the maximal elements (all of them on a tie)
        const typename GradSink<T>::Target target = sink.full_write(0);
        tensor::MaxAlongAdjoint(in.value(0), a, y, gy, target.grad, target.beta != T(0));
      });
}

template <typename T>
BasicVar<T> Mean(const BasicVar<T>& x) {
  return MulScalar(Sum(x), 1.0 / static_cast<double>(x.value().size()));
}

template <typename T>
BasicVar<T> Mean(const BasicVar<T>& x, int axis, bool keep_dims) {
  return MulScalar(Sum(x, axis, keep_dims), 1.0 / static_cast<double>(x.dim(axis)));
}

template <typename T>
BasicVar<T> Min(const BasicVar<T>& x, int axis, bool keep_dims) {
  return Neg(Max(Neg(x), axis, keep_dims));
}

#define CTXRL_INSTANTIATE(T)                                        \
  template BasicVar<T> Sum<T>(const BasicVar<T>&);                  \
  template BasicVar<T> Sum<T>(const BasicVar<T>&, int, bool);       \
  template BasicVar<T> Max<T>(const BasicVar<T>&, int, bool);       \
  template BasicVar<T> Mean<T>(const BasicVar<T>&);                 \
  template BasicVar<T> Mean<T>(const BasicVar<T>&, int, bool);      \
  template BasicVar<T> Min<T>(const BasicVar<T>&, int, bool);
CTXRL_INSTANTIATE(float)
CTXRL_INSTANTIATE(double)
#undef CTXRL_INSTANTIATE

}  // namespace ctxrl::autodiff
