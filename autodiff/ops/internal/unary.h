// File: autodiff/ops/internal/unary.h
//
// Builds an elementwise op from two Eigen array expressions: y = fwd(x) and
// dx += bwd(x, y, dy). Used by activation.cc and math.cc.
#ifndef CTXRL_AUTODIFF_OPS_INTERNAL_UNARY_H_
#define CTXRL_AUTODIFF_OPS_INTERNAL_UNARY_H_

#include "autodiff/op.h"

namespace ctxrl::autodiff::internal {

template <typename T, typename Forward, typename Backward>
BasicVar<T> UnaryOp(const OpDef& op, const BasicVar<T>& x, Forward fwd, Backward bwd) {
  return MakeOp<T>(
      op, x.shape(), {x},
      [fwd](const OpInputs<T>& in, const tensor::BasicTensor<T>& y) {
        y.array() = fwd(in.value(0).array());
      },
      [bwd](const OpInputs<T>& in, const tensor::BasicTensor<T>& y,
            const tensor::BasicTensor<T>& gy, GradSink<T>& sink) {
        if (!sink.needs(0)) return;
        const typename GradSink<T>::Target target = sink.full_write(0);
        if (target.beta == T(0)) {
          target.grad.array() = bwd(in.value(0).array(), y.array(), gy.array());
        } else {
          target.grad.array() += bwd(in.value(0).array(), y.array(), gy.array());
        }
      });
}

}  // namespace ctxrl::autodiff::internal

#endif  // CTXRL_AUTODIFF_OPS_INTERNAL_UNARY_H_
