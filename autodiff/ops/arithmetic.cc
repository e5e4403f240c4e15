#include "autodiff/ops/arithmetic.h"

#include "autodiff/op.h"
#include "base/check.h"
#include "tensor/broadcast.h"

namespace ctxrl::autodiff {
namespace {

using tensor::BroadcastBinary;
using tensor::BroadcastShapeOrDie;

CTXRL_AUTODIFF_ELEMENTWISE_OP(kAdd, "add");
CTXRL_AUTODIFF_ELEMENTWISE_OP(kSub, "sub");
CTXRL_AUTODIFF_ELEMENTWISE_OP(kMul, "mul");
CTXRL_AUTODIFF_ELEMENTWISE_OP(kDiv, "div");
CTXRL_AUTODIFF_ELEMENTWISE_OP(kMinimum, "minimum");
CTXRL_AUTODIFF_ELEMENTWISE_OP(kNeg, "neg");
CTXRL_AUTODIFF_ELEMENTWISE_OP(kAddScalar, "add_scalar");
CTXRL_AUTODIFF_ELEMENTWISE_OP(kMulScalar, "mul_scalar");

}  // namespace

template <typename T>
BasicVar<T> Add(const BasicVar<T>& a, const BasicVar<T>& b) {
  const tensor::Shape shape = BroadcastShapeOrDie(a.shape(), b.shape(), "Add");
  return MakeOp<T>(
      kAdd, shape, {a, b},
      [](const OpInputs<T>& in, const tensor::BasicTensor<T>& y) {
        BroadcastBinary(in.value(0), in.value(1), y, false,
                        [](const auto& u, const auto& v) { return u + v; });
      },
      [](const OpInputs<T>&, const tensor::BasicTensor<T>&, const tensor::BasicTensor<T>& gy,
         GradSink<T>& sink) {
        for (int i = 0; i < 2; ++i) {
          if (sink.needs(i)) AccumulateSum(sink, i, gy, T(1));
        }
      });
}

template <typename T>
BasicVar<T> Sub(const BasicVar<T>& a, const BasicVar<T>& b) {
  const tensor::Shape shape = BroadcastShapeOrDie(a.shape(), b.shape(), "Sub");
  return MakeOp<T>(
      kSub, shape, {a, b},
      [](const OpInputs<T>& in, const tensor::BasicTensor<T>& y) {
        BroadcastBinary(in.value(0), in.value(1), y, false,
                        [](const auto& u, const auto& v) { return u - v; });
      },
      [](const OpInputs<T>&, const tensor::BasicTensor<T>&, const tensor::BasicTensor<T>& gy,
         GradSink<T>& sink) {
        if (sink.needs(0)) AccumulateSum(sink, 0, gy, T(1));
        if (sink.needs(1)) AccumulateSum(sink, 1, gy, T(-1));
      });
}

template <typename T>
BasicVar<T> Mul(const BasicVar<T>& a, const BasicVar<T>& b) {
  const tensor::Shape shape = BroadcastShapeOrDie(a.shape(), b.shape(), "Mul");
  return MakeOp<T>(
      kMul, shape, {a, b},
      [](const OpInputs<T>& in, const tensor::BasicTensor<T>& y) {
        BroadcastBinary(in.value(0), in.value(1), y, false,
                        [](const auto& u, const auto& v) { return u * v; });
      },
      [](const OpInputs<T>& in, const tensor::BasicTensor<T>& y, const tensor::BasicTensor<T>& gy,
         GradSink<T>& sink) {
        // d(a*b)/da = b, d(a*b)/db = a
        if (sink.needs(0)) {
          AccumulateUnbroadcast(sink.grad(0), gy, in.value(1), y.shape(),
                                [](const auto& g, const auto& v) { return g * v; });
        }
        if (sink.needs(1)) {
          AccumulateUnbroadcast(sink.grad(1), gy, in.value(0), y.shape(),
                                [](const auto& g, const auto& u) { return g * u; });
        }
      });
}

template <typename T>
BasicVar<T> Div(const BasicVar<T>& a, const BasicVar<T>& b) {
  const tensor::Shape shape = BroadcastShapeOrDie(a.shape(), b.shape(), "Div");
  return MakeOp<T>(
      kDiv, shape, {a, b},
      [](const OpInputs<T>& in, const tensor::BasicTensor<T>& y) {
        BroadcastBinary(in.value(0), in.value(1), y, false,
                        [](const auto& u, const auto& v) { return u / v; });
      },
      [](const OpInputs<T>& in, const tensor::BasicTensor<T>& y, const tensor::BasicTensor<T>& gy,
         GradSink<T>& sink) {
        // d(a/b)/da = 1/b; d(a/b)/db = -a/b^2 = -y/b
        if (sink.needs(0)) {
          AccumulateUnbroadcast(sink.grad(0), gy, in.value(1), y.shape(),
                                [](const auto& g, const auto& v) { return g / v; });
        }
        if (sink.needs(1)) {
          tensor::BasicTensor<T> gy_y = tensor::BasicTensor<T>::Empty(y.shape());
          gy_y.array() = gy.array() * y.array();
          AccumulateUnbroadcast(sink.grad(1), gy_y, in.value(1), y.shape(),
                                [](const auto& gyy, const auto& v) { return -gyy / v; });
        }
      });
}

template <typename T>
BasicVar<T> Minimum(const BasicVar<T>& a, const BasicVar<T>& b) {
  CTXRL_CHECK(a.shape() == b.shape())
      << "Minimum of " << a.ShapeString() << " and " << b.ShapeString();
  return MakeOp<T>(
      kMinimum, a.shape(), {a, b},
      [](const OpInputs<T>& in, const tensor::BasicTensor<T>& y) {
        y.array() = in.value(0).array().min(in.value(1).array());
      },
      [](const OpInputs<T>& in, const tensor::BasicTensor<T>& y, const tensor::BasicTensor<T>& gy,
         GradSink<T>& sink) {
        // dy reaches the smaller operand (both on a tie)
        for (int i = 0; i < 2; ++i) {
          if (!sink.needs(i)) continue;
          sink.grad(i).array() += (in.value(i).array() == y.array()).select(gy.array(), T(0));
        }
      });
}

template <typename T>
BasicVar<T> Neg(const BasicVar<T>& x) {
  return MakeOp<T>(
      kNeg, x.shape(), {x},
      [](const OpInputs<T>& in, const tensor::BasicTensor<T>& y) {
        y.array() = -in.value(0).array();
      },
      [](const OpInputs<T>&, const tensor::BasicTensor<T>&, const tensor::BasicTensor<T>& gy,
         GradSink<T>& sink) {
        if (sink.needs(0)) sink.grad(0).array() -= gy.array();
      });
}

template <typename T>
BasicVar<T> AddScalar(const BasicVar<T>& x, double s) {
  const T c = static_cast<T>(s);
  return MakeOp<T>(
      kAddScalar, x.shape(), {x},
      [c](const OpInputs<T>& in, const tensor::BasicTensor<T>& y) {
        y.array() = in.value(0).array() + c;
      },
      [](const OpInputs<T>&, const tensor::BasicTensor<T>&, const tensor::BasicTensor<T>& gy,
         GradSink<T>& sink) {
        if (sink.needs(0)) sink.grad(0).array() += gy.array();
      });
}

template <typename T>
BasicVar<T> MulScalar(const BasicVar<T>& x, double s) {
  const T c = static_cast<T>(s);
  return MakeOp<T>(
      kMulScalar, x.shape(), {x},
      [c](const OpInputs<T>& in, const tensor::BasicTensor<T>& y) {
        y.array() = in.value(0).array() * c;
      },
      [c](const OpInputs<T>&, const tensor::BasicTensor<T>&, const tensor::BasicTensor<T>& gy,
          GradSink<T>& sink) {
        if (sink.needs(0)) sink.grad(0).array() += gy.array() * c;
      });
}

#define CTXRL_INSTANTIATE(T)                                                     \
  template BasicVar<T> Add<T>(const BasicVar<T>&, const BasicVar<T>&);           \
  template BasicVar<T> Sub<T>(const BasicVar<T>&, const BasicVar<T>&);           \
  template BasicVar<T> Mul<T>(const BasicVar<T>&, const BasicVar<T>&);           \
  template BasicVar<T> Div<T>(const BasicVar<T>&, const BasicVar<T>&);           \
  template BasicVar<T> Minimum<T>(const BasicVar<T>&, const BasicVar<T>&);       \
  template BasicVar<T> Neg<T>(const BasicVar<T>&);                               \
  template BasicVar<T> AddScalar<T>(const BasicVar<T>&, double);                 \
  template BasicVar<T> MulScalar<T>(const BasicVar<T>&, double);
CTXRL_INSTANTIATE(float)
CTXRL_INSTANTIATE(double)
#undef CTXRL_INSTANTIATE

}  // namespace ctxrl::autodiff
