#include "tensor/broadcast.h"

namespace ctxrl::tensor {
namespace {

// strides of `operand` when read at the positions of `out` (0 on broadcast dimensions),
// with operand's dims right-aligned to out's rank
std::array<int64_t, kMaxRank> BroadcastStrides(const Shape& operand, const Shape& out) {
  std::array<int64_t, kMaxRank> strides{};
  int64_t stride = 1;
  for (int i = out.rank() - 1; i >= 0; --i) {
    const int j = operand.rank() - out.rank() + i;
    const int64_t d = j >= 0 ? operand.dim(j) : 1;
    strides[static_cast<size_t>(i)] = (d == 1 && out.dim(i) != 1) ? 0 : stride;
    stride *= d;
  }
  return strides;
}

}  // namespace

Shape BroadcastShapeOrDie(const Shape& a, const Shape& b, const char* op) {
  bool ok = false;
  Shape out = BroadcastShapes(a, b, &ok);
  CTXRL_CHECK(ok) << op << ": shapes " << a.ToString() << " and " << b.ToString()
                  << " do not broadcast";
  return out;
}

BroadcastPlan MakeBroadcastPlan(const Shape& a, const Shape& b, const Shape& out) {
  bool ok_a = false, ok_b = false;
  const Shape a_out = BroadcastShapes(a, out, &ok_a), b_out = BroadcastShapes(b, out, &ok_b);
  CTXRL_CHECK(ok_a && ok_b && a_out == out && b_out == out)
      << "broadcast of " << a.ToString() << " and " << b.ToString() << " to " << out.ToString();
  const auto sa = BroadcastStrides(a, out), sb = BroadcastStrides(b, out);
  BroadcastPlan plan;
  // drop size-1 dims, then merge a dim into the next when both operands continue contiguously
  for (int i = 0; i < out.rank(); ++i) {
    const int64_t d = out.dim(i);
    if (d == 1) continue;
    const size_t k = static_cast<size_t>(i);
    if (plan.rank > 0) {
      const size_t p = static_cast<size_t>(plan.rank - 1);
      if (plan.a_strides[p] == sa[k] * d && plan.b_strides[p] == sb[k] * d) {
        plan.dims[p] *= d;
        plan.a_strides[p] = sa[k];
        plan.b_strides[p] = sb[k];
        continue;
      }
    }
    const size_t q = static_cast<size_t>(plan.rank++);
    plan.dims[q] = d;
    plan.a_strides[q] = sa[k];
    plan.b_strides[q] = sb[k];
  }
  if (plan.rank == 0) {  // a scalar result
    plan.rank = 1;
    plan.dims[0] = out.num_elements();
    plan.a_strides[0] = plan.b_strides[0] = out.num_elements() == 1 ? 1 : 0;
  }
  return plan;
}

template <typename T>
void SumToShape(const BasicTensor<T>& source, const BasicTensor<T>& target, bool accumulate,
                T scale) {
  // the plan walks `source` (a = source, full; b = target, broadcast)
  const BroadcastPlan plan = MakeBroadcastPlan(source.shape(), target.shape(), source.shape());
  if (!accumulate) target.SetZero();
  if (source.size() == 0) return;
  using Array = Eigen::Array<T, Eigen::Dynamic, 1>;
  const int r = plan.rank;
  const int64_t n = plan.dims[static_cast<size_t>(r - 1)];
  const int64_t st = plan.b_strides[static_cast<size_t>(r - 1)];
  std::array<int64_t, 3> od{1, 1, 1}, ot{0, 0, 0};
  for (int i = 0; i < r - 1; ++i) {
    const size_t k = static_cast<size_t>(3 - (r - 1) + i);
    od[k] = plan.dims[static_cast<size_t>(i)];
    ot[k] = plan.b_strides[static_cast<size_t>(i)];
  }
  const T* ps = source.data();
  T* pt = target.data();
  for (int64_t i0 = 0; i0 < od[0]; ++i0) {
    for (int64_t i1 = 0; i1 < od[1]; ++i1) {
      for (int64_t i2 = 0; i2 < od[2]; ++i2) {
        const T* src = ps + ((i0 * od[1] + i1) * od[2] + i2) * n;
        T* dst = pt + i0 * ot[0] + i1 * ot[1] + i2 * ot[2];
        Eigen::Map<const Array> s(src, n);
        if (st == 0) {
          *dst += scale * s.sum();
        } else if (scale == T(1)) {
          Eigen::Map<Array>(dst, n) += s;
        } else {
          Eigen::Map<Array>(dst, n) += scale * s;
        }
      }
    }
  }
}

template <typename T>
BasicTensor<T> SumToShape(const BasicTensor<T>& source, const Shape& shape) {
  BasicTensor<T> out = BasicTensor<T>::Empty(shape);
  SumToShape(source, out, /*accumulate=*/false);
  return out;
}

template <typename T>
BasicTensor<T> BroadcastTo(const BasicTensor<T>& source, const Shape& shape) {
  BasicTensor<T> out = BasicTensor<T>::Empty(shape);
  BasicTensor<T> zero = BasicTensor<T>::Zeros(Shape());
  BroadcastBinary(source, zero, out, false, [](const auto& x, const auto& y) { return x + y; });
  return out;
}

#define CTXRL_INSTANTIATE(T)                                                            \
  template void SumToShape<T>(const BasicTensor<T>&, const BasicTensor<T>&, bool, T);   \
  template BasicTensor<T> SumToShape<T>(const BasicTensor<T>&, const Shape&);           \
  template BasicTensor<T> BroadcastTo<T>(const BasicTensor<T>&, const Shape&);
CTXRL_INSTANTIATE(float)
CTXRL_INSTANTIATE(double)
#undef CTXRL_INSTANTIATE

}  // namespace ctxrl::tensor
