#include "tensor/reduce.h"

#include <limits>

#include "base/check.h"
#include "tensor/broadcast.h"

namespace ctxrl::tensor {

AxisSplit SplitAroundAxis(const Shape& shape, int axis) {
  const int a = shape.NormalizeAxis(axis);
  AxisSplit split;
  for (int i = 0; i < a; ++i) split.outer *= shape.dim(i);
  split.size = shape.dim(a);
  for (int i = a + 1; i < shape.rank(); ++i) split.inner *= shape.dim(i);
  return split;
}

template <typename T>
BasicTensor<T> SumAll(const BasicTensor<T>& x) {
  return BasicTensor<T>::Scalar0(x.array().sum());
}

template <typename T>
BasicTensor<T> SumAlong(const BasicTensor<T>& x, int axis, bool keep_dims) {
  const int a = x.shape().NormalizeAxis(axis);
  BasicTensor<T> out = SumToShape(x, x.shape().WithDim(a, 1));
  return keep_dims ? out : out.Reshape(x.shape().WithDim(a, -1));
}

template <typename T>
void MaxAlongInto(const BasicTensor<T>& x, int axis, const BasicTensor<T>& out) {
  const int a = x.shape().NormalizeAxis(axis);
  CTXRL_CHECK_GT(x.shape().dim(a), 0) << "MaxAlong an empty axis of " << x.ShapeString();
  const AxisSplit s = SplitAroundAxis(x.shape(), a);
  CTXRL_CHECK_EQ(out.size(), s.outer * s.inner)
      << "MaxAlongInto " << out.ShapeString() << " for axis " << a << " of " << x.ShapeString();
  using Array = Eigen::Array<T, Eigen::Dynamic, 1>;
  for (int64_t o = 0; o < s.outer; ++o) {
    Eigen::Map<Array> dst(out.data() + o * s.inner, s.inner);
    dst = Eigen::Map<const Array>(x.data() + o * s.size * s.inner, s.inner);
    for (int64_t k = 1; k < s.size; ++k) {
      dst = dst.max(Eigen::Map<const Array>(x.data() + (o * s.size + k) * s.inner, s.inner));
    }
  }
}

template <typename T>
BasicTensor<T> MaxAlong(const BasicTensor<T>& x, int axis, bool keep_dims) {
  const int a = x.shape().NormalizeAxis(axis);
  BasicTensor<T> out = BasicTensor<T>::Empty(x.shape().WithDim(a, keep_dims ? 1 : -1));
  MaxAlongInto(x, a, out);
  return out;
}

template <typename T>
void MaxAlongAdjoint(const BasicTensor<T>& x, int axis, const BasicTensor<T>& y,
                     const BasicTensor<T>& dy, const BasicTensor<T>& target, bool accumulate) {
  const int a = x.shape().NormalizeAxis(axis);
  const AxisSplit s = SplitAroundAxis(x.shape(), a);
  CTXRL_CHECK(y.size() == s.outer * s.inner && dy.size() == y.size() &&
              target.shape() == x.shape())
      << "MaxAlongAdjoint x " << x.ShapeString() << " axis " << a << " y " << y.ShapeString()
      << " dy " << dy.ShapeString() << " target " << target.ShapeString();
  using Array = Eigen::Array<T, Eigen::Dynamic, 1>;
  for (int64_t o = 0; o < s.outer; ++o) {
    const Eigen::Map<const Array> m(y.data() + o * s.inner, s.inner);
    const Eigen::Map<const Array> g(dy.data() + o * s.inner, s.inner);
    for (int64_t k = 0; k < s.size; ++k) {
      const int64_t row = (o * s.size + k) * s.inner;
      const Eigen::Map<const Array> u(x.data() + row, s.inner);
      Eigen::Map<Array> t(target.data() + row, s.inner);
      if (accumulate) {
        t += (u == m).select(g, T(0));
      } else {
        t = (u == m).select(g, T(0));
      }
    }
  }
}

#define CTXRL_INSTANTIATE(T)                                              \
  template BasicTensor<T> SumAll<T>(const BasicTensor<T>&);               \
  template BasicTensor<T> SumAlong<T>(const BasicTensor<T>&, int, bool);  \
  template BasicTensor<T> MaxAlong<T>(const BasicTensor<T>&, int, bool);  \
  template void MaxAlongInto<T>(const BasicTensor<T>&, int, const BasicTensor<T>&); \
  template void MaxAlongAdjoint<T>(const BasicTensor<T>&, int, const BasicTensor<T>&, \
                                   const BasicTensor<T>&, const BasicTensor<T>&, bool);
CTXRL_INSTANTIATE(float)
CTXRL_INSTANTIATE(double)
#undef CTXRL_INSTANTIATE

}  // namespace ctxrl::tensor
