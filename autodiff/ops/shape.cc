#include "autodiff/ops/shape.h"

#include <numeric>

#include "autodiff/op.h"
#include "base/check.h"
#include "tensor/broadcast.h"
#include "tensor/shape_ops.h"

namespace ctxrl::autodiff {
namespace {

using tensor::BasicTensor;

CTXRL_AUTODIFF_OP(kReshape, "reshape");
CTXRL_AUTODIFF_OP(kConcat, "concat");
CTXRL_AUTODIFF_OP(kSlice, "slice");
CTXRL_AUTODIFF_OP(kIndexSelect, "index_select");
CTXRL_AUTODIFF_OP(kPermute, "permute");
CTXRL_AUTODIFF_OP(kBroadcastTo, "broadcast_to");
CTXRL_AUTODIFF_OP(kWhere, "where");

}  // namespace

template <typename T>
BasicVar<T> Reshape(const BasicVar<T>& x, const tensor::Shape& shape) {
  CTXRL_CHECK_EQ(shape.num_elements(), x.value().size())
      << "Reshape " << x.ShapeString() << " to " << shape.ToString();
  return MakeViewOp<T>(kReshape, x.value().Reshape(shape), x,
                       [](const OpInputs<T>& in, const BasicTensor<T>&, const BasicTensor<T>& gy,
                          GradSink<T>& sink) {
                         if (sink.needs(0)) sink.grad(0).array() += gy.array();
                         (void)in;
                       });
}

template <typename T>
BasicVar<T> Concat(const std::vector<BasicVar<T>>& parts, int axis) {
  CTXRL_CHECK(!parts.empty()) << "Concat of no Vars";
  const int a = parts[0].shape().NormalizeAxis(axis);
  int64_t total = 0;
  for (const BasicVar<T>& p : parts) {
    CTXRL_CHECK(p.rank() == parts[0].rank() &&
                p.shape().WithDim(a, 1) == parts[0].shape().WithDim(a, 1))
        << "Concat along axis " << a << ": " << parts[0].ShapeString() << " vs "
        << p.ShapeString();
    total += p.dim(a);
  }
  return MakeOp<T>(
      kConcat, parts[0].shape().WithDim(a, total), parts,
      [a](const OpInputs<T>& in, const BasicTensor<T>& y) {
        int64_t offset = 0;
        for (int i = 0; i < in.size(); ++i) {
          tensor::CopyIntoSlice(in.value(i), a, offset, y);
          offset += in.value(i).dim(a);
        }
      },
      [a](const OpInputs<T>& in, const BasicTensor<T>&, const BasicTensor<T>& gy,
          GradSink<T>& sink) {
        int64_t offset = 0;
        for (int i = 0; i < in.size(); ++i) {
          if (sink.needs(i)) {
            const typename GradSink<T>::Target target = sink.full_write(i);
            tensor::SliceInto(gy, a, offset, target.grad, /*accumulate=*/target.beta != T(0));
          }
          offset += in.value(i).dim(a);
        }
      });
}

template <typename T>
BasicVar<T> Slice(const BasicVar<T>& x, int axis, int64_t start, int64_t length) {
  const int a = x.shape().NormalizeAxis(axis);
  CTXRL_CHECK(start >= 0 && length >= 0 && start + length <= x.dim(a))
      << "Slice [" << start << ", " << start + length << ") along axis " << a << " of "
      << x.ShapeString();
  return MakeOp<T>(
      kSlice, x.shape().WithDim(a, length), {x},
      [a, start, length](const OpInputs<T>& in, const BasicTensor<T>& y) {
        y.CopyFrom(tensor::Slice(in.value(0), a, start, length));
      },
      [a, start](const OpInputs<T>&, const BasicTensor<T>&, const BasicTensor<T>& gy,
                 GradSink<T>& sink) {
        if (sink.needs(0)) tensor::SliceAdd(gy, a, start, sink.grad(0));
      });
}

template <typename T>
std::vector<BasicVar<T>> Split(const BasicVar<T>& x, int axis, const std::vector<int64_t>& sizes) {
  const int a = x.shape().NormalizeAxis(axis);
  CTXRL_CHECK_EQ(std::accumulate(sizes.begin(), sizes.end(), int64_t{0}), x.dim(a))
      << "Split sizes must cover axis " << a << " of " << x.ShapeString();
  std::vector<BasicVar<T>> parts;
  int64_t start = 0;
  for (int64_t size : sizes) {
    parts.push_back(Slice(x, a, start, size));
    start += size;
  }
  return parts;
}

template <typename T>
BasicVar<T> IndexSelect(const BasicVar<T>& x, int axis, std::vector<int64_t> indices) {
  const int a = x.shape().NormalizeAxis(axis);
  for (int64_t k : indices) {
    CTXRL_CHECK(k >= 0 && k < x.dim(a))
        << "IndexSelect index " << k << " along axis " << a << " of " << x.ShapeString();
  }
  const tensor::Shape shape = x.shape().WithDim(a, static_cast<int64_t>(indices.size()));
  auto shared = std::make_shared<const std::vector<int64_t>>(std::move(indices));
  return MakeOp<T>(
      kIndexSelect, shape, {x},
      [a, shared](const OpInputs<T>& in, const BasicTensor<T>& y) {
        y.CopyFrom(tensor::IndexSelect(in.value(0), a, *shared));
      },
      [a, shared](const OpInputs<T>&, const BasicTensor<T>&, const BasicTensor<T>& gy,
                  GradSink<T>& sink) {
        if (sink.needs(0)) tensor::IndexAdd(gy, a, *shared, sink.grad(0));
      });
}

template <typename T>
BasicVar<T> Permute(const BasicVar<T>& x, std::vector<int> permutation) {
  const tensor::Shape shape = tensor::PermutedShape(x.shape(), permutation);
  const std::vector<int> inverse = tensor::InversePermutation(permutation);
  return MakeOp<T>(
      kPermute, shape, {x},
      [permutation](const OpInputs<T>& in, const BasicTensor<T>& y) {
        tensor::PermuteInto(in.value(0), permutation, y);
      },
      [inverse](const OpInputs<T>&, const BasicTensor<T>&, const BasicTensor<T>& gy,
                GradSink<T>& sink) {
        if (sink.needs(0)) sink.grad(0).array() += tensor::Permute(gy, inverse).array();
      });
}

template <typename T>
BasicVar<T> Transpose(const BasicVar<T>& x) {
  CTXRL_CHECK_GE(x.rank(), 2) << "Transpose of " << x.ShapeString();
  std::vector<int> permutation(static_cast<size_t>(x.rank()));
  std::iota(permutation.begin(), permutation.end(), 0);
  std::swap(permutation[permutation.size() - 1], permutation[permutation.size() - 2]);
  return Permute(x, permutation);
}

template <typename T>
BasicVar<T> BroadcastTo(const BasicVar<T>& x, const tensor::Shape& shape) {
  CTXRL_CHECK(tensor::BroadcastShapeOrDie(x.shape(), shape, "BroadcastTo") == shape)
      << "BroadcastTo: " << x.ShapeString() << " does not broadcast to " << shape.ToString();
  return MakeOp<T>(
      kBroadcastTo, shape, {x},
      [](const OpInputs<T>& in, const BasicTensor<T>& y) {
        tensor::BroadcastBinary(in.value(0), in.value(0), y, false,
                                [](const auto& u, const auto&) { return u; });
      },
      [](const OpInputs<T>&, const BasicTensor<T>&, const BasicTensor<T>& gy, GradSink<T>& sink) {
        if (sink.needs(0)) tensor::SumToShape(gy, sink.grad(0), /*accumulate=*/true);
      });
}

template <typename T>
BasicVar<T> Where(const BasicTensor<T>& condition, const BasicVar<T>& a, const BasicVar<T>& b) {
  CTXRL_CHECK(condition.shape() == a.shape() && a.shape() == b.shape())
      << "Where: condition " << condition.ShapeString() << ", a " << a.ShapeString() << ", b "
      << b.ShapeString() << " must have equal shapes";
  return MakeOp<T>(
      kWhere, a.shape(), {a, b},
      [condition](const OpInputs<T>& in, const BasicTensor<T>& y) {
        y.array() = (condition.array() != T(0)).select(in.value(0).array(), in.value(1).array());
      },
      [condition](const OpInputs<T>&, const BasicTensor<T>&, const BasicTensor<T>& gy,
                  GradSink<T>& sink) {
        const auto on = condition.array() != T(0);
        if (sink.needs(0)) sink.grad(0).array() += on.select(gy.array(), T(0));
        if (sink.needs(1)) sink.grad(1).array() += on.select(T(0), gy.array());
      });
}

#define CTXRL_INSTANTIATE(T)                                                          \
  template BasicVar<T> Reshape<T>(const BasicVar<T>&, const tensor::Shape&);          \
  template BasicVar<T> Concat<T>(const std::vector<BasicVar<T>>&, int);               \
  template BasicVar<T> Slice<T>(const BasicVar<T>&, int, int64_t, int64_t);           \
  template std::vector<BasicVar<T>> Split<T>(const BasicVar<T>&, int,                 \
                                             const std::vector<int64_t>&);            \
  template BasicVar<T> IndexSelect<T>(const BasicVar<T>&, int, std::vector<int64_t>); \
  template BasicVar<T> Permute<T>(const BasicVar<T>&, std::vector<int>);              \
  template BasicVar<T> Transpose<T>(const BasicVar<T>&);                              \
  template BasicVar<T> BroadcastTo<T>(const BasicVar<T>&, const tensor::Shape&);      \
  template BasicVar<T> Where<T>(const BasicTensor<T>&, const BasicVar<T>&, const BasicVar<T>&);
CTXRL_INSTANTIATE(float)
CTXRL_INSTANTIATE(double)
#undef CTXRL_INSTANTIATE

}  // namespace ctxrl::autodiff
