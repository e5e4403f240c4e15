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
BasicTensor<T> MaxAlong(const BasicTensor<T>& x, int axis, bool keep_dims) {
  const int a = x.shape().NormalizeAxis(axis);
  CTXRL_CHECK_GT(x.shape().dim(a), 0) << "MaxAlong an empty axis of " << x.ShapeString();
  const AxisSplit s = SplitAroundAxis(x.shape(), a);
  BasicTensor<T> out = BasicTensor<T>::Full(x.shape().WithDim(a, keep_dims ? 1 : -1),
                                            -std::numeric_limits<T>::infinity());
  using Array = Eigen::Array<T, Eigen::Dynamic, 1>;
  for (int64_t o = 0; o < s.outer; ++o) {
    Eigen::Map<Array> dst(out.data() + o * s.inner, s.inner);
    for (int64_t k = 0; k < s.size; ++k) {
      dst = dst.max(Eigen::Map<const Array>(x.data() + (o * s.size + k) * s.inner, s.inner));
    }
  }
  return out;
}

#define CTXRL_INSTANTIATE(T)                                              \
  template BasicTensor<T> SumAll<T>(const BasicTensor<T>&);               \
  template BasicTensor<T> SumAlong<T>(const BasicTensor<T>&, int, bool);  \
  template BasicTensor<T> MaxAlong<T>(const BasicTensor<T>&, int, bool);
CTXRL_INSTANTIATE(float)
CTXRL_INSTANTIATE(double)
#undef CTXRL_INSTANTIATE

}  // namespace ctxrl::tensor
