#include "tensor/shape_ops.h"

#include <algorithm>
#include <array>
#include <cstring>

#include "base/check.h"
#include "tensor/reduce.h"

namespace ctxrl::tensor {

template <typename T>
BasicTensor<T> Concat(absl::Span<const BasicTensor<T>> parts, int axis) {
  CTXRL_CHECK(!parts.empty()) << "Concat of no tensors";
  const Shape& first = parts[0].shape();
  const int a = first.NormalizeAxis(axis);
  int64_t total = 0;
  for (const BasicTensor<T>& p : parts) {
    CTXRL_CHECK(p.rank() == first.rank() && p.shape().WithDim(a, 1) == first.WithDim(a, 1))
        << "Concat along axis " << a << ": " << first.ToString() << " vs " << p.ShapeString();
    total += p.shape().dim(a);
  }
  BasicTensor<T> out = BasicTensor<T>::Empty(first.WithDim(a, total));
  int64_t offset = 0;
  for (const BasicTensor<T>& p : parts) {
    CopyIntoSlice(p, a, offset, out);
    offset += p.shape().dim(a);
  }
  return out;
}

template <typename T>
BasicTensor<T> Slice(const BasicTensor<T>& x, int axis, int64_t start, int64_t length) {
  const int a = x.shape().NormalizeAxis(axis);
  CTXRL_CHECK(start >= 0 && length >= 0 && start + length <= x.shape().dim(a))
      << "Slice [" << start << ", " << start + length << ") along axis " << a << " of "
      << x.ShapeString();
  BasicTensor<T> out = BasicTensor<T>::Empty(x.shape().WithDim(a, length));
  const AxisSplit s = SplitAroundAxis(x.shape(), a);
  for (int64_t o = 0; o < s.outer; ++o) {
    std::copy_n(x.data() + (o * s.size + start) * s.inner, length * s.inner,
                out.data() + o * length * s.inner);
  }
  return out;
}

template <typename T>
void SliceInto(const BasicTensor<T>& source, int axis, int64_t start, const BasicTensor<T>& target,
               bool accumulate) {
  const int a = source.shape().NormalizeAxis(axis);
  const int64_t length = target.shape().dim(a);
  CTXRL_CHECK(target.shape() == source.shape().WithDim(a, length) && start >= 0 &&
              start + length <= source.shape().dim(a))
      << "SliceInto [" << start << ", " << start + length << ") along axis " << a << " of "
      << source.ShapeString() << " into " << target.ShapeString();
  const AxisSplit s = SplitAroundAxis(source.shape(), a);
  using Array = Eigen::Array<T, Eigen::Dynamic, 1>;
  for (int64_t o = 0; o < s.outer; ++o) {
    Eigen::Map<const Array> from(source.data() + (o * s.size + start) * s.inner, length * s.inner);
    Eigen::Map<Array> to(target.data() + o * length * s.inner, length * s.inner);
    if (accumulate) {
      to += from;
    } else {
      to = from;
    }
  }
}

namespace {

// target[..., start:start + source's extent, ...] (+)= source
template <typename T>
void WriteSlice(const BasicTensor<T>& source, int axis, int64_t start, const BasicTensor<T>& target,
                bool accumulate, const char* op) {
  const int a = target.shape().NormalizeAxis(axis);
  const int64_t length = source.shape().dim(a);
  CTXRL_CHECK(source.shape() == target.shape().WithDim(a, length) && start >= 0 &&
              start + length <= target.shape().dim(a))
      << op << " " << source.ShapeString() << " at " << start << " along axis " << a
      << " into " << target.ShapeString();
  const AxisSplit s = SplitAroundAxis(target.shape(), a);
  using Array = Eigen::Array<T, Eigen::Dynamic, 1>;
  for (int64_t o = 0; o < s.outer; ++o) {
    Eigen::Map<Array> to(target.data() + (o * s.size + start) * s.inner, length * s.inner);
    const Eigen::Map<const Array> from(source.data() + o * length * s.inner, length * s.inner);
    if (accumulate) {
      to += from;
    } else {
      to = from;
    }
  }
}

}  // namespace

template <typename T>
void CopyIntoSlice(const BasicTensor<T>& source, int axis, int64_t start,
                   const BasicTensor<T>& target) {
  WriteSlice(source, axis, start, target, /*accumulate=*/false, "CopyIntoSlice");
}

template <typename T>
void SliceAdd(const BasicTensor<T>& source, int axis, int64_t start,
              const BasicTensor<T>& target) {
  WriteSlice(source, axis, start, target, /*accumulate=*/true, "SliceAdd");
}

template <typename T>
BasicTensor<T> IndexSelect(const BasicTensor<T>& x, int axis, absl::Span<const int64_t> indices) {
  const int a = x.shape().NormalizeAxis(axis);
  const AxisSplit s = SplitAroundAxis(x.shape(), a);
  const int64_t n = static_cast<int64_t>(indices.size());
  BasicTensor<T> out = BasicTensor<T>::Empty(x.shape().WithDim(a, n));
  for (int64_t i = 0; i < n; ++i) {
    const int64_t k = indices[static_cast<size_t>(i)];
    CTXRL_CHECK(k >= 0 && k < s.size)
        << "IndexSelect index " << k << " along axis " << a << " of " << x.ShapeString();
  }
  for (int64_t o = 0; o < s.outer; ++o) {
    for (int64_t i = 0; i < n; ++i) {
      std::copy_n(x.data() + (o * s.size + indices[static_cast<size_t>(i)]) * s.inner, s.inner,
                  out.data() + (o * n + i) * s.inner);
    }
  }
  return out;
}

template <typename T>
void IndexAdd(const BasicTensor<T>& source, int axis, absl::Span<const int64_t> indices,
              const BasicTensor<T>& target) {
  const int a = target.shape().NormalizeAxis(axis);
  const int64_t n = static_cast<int64_t>(indices.size());
  CTXRL_CHECK(source.shape() == target.shape().WithDim(a, n))
      << "IndexAdd " << source.ShapeString() << " into " << target.ShapeString();
  const AxisSplit s = SplitAroundAxis(target.shape(), a);
  using Array = Eigen::Array<T, Eigen::Dynamic, 1>;
  for (int64_t o = 0; o < s.outer; ++o) {
    for (int64_t i = 0; i < n; ++i) {
      const int64_t k = indices[static_cast<size_t>(i)];
      CTXRL_CHECK(k >= 0 && k < s.size) << "IndexAdd index " << k << " of " << target.ShapeString();
      Eigen::Map<Array>(target.data() + (o * s.size + k) * s.inner, s.inner) +=
          Eigen::Map<const Array>(source.data() + (o * n + i) * s.inner, s.inner);
    }
  }
}

std::vector<int> InversePermutation(absl::Span<const int> permutation) {
  std::vector<int> inverse(permutation.size());
  for (size_t i = 0; i < permutation.size(); ++i) {
    inverse[static_cast<size_t>(permutation[i])] = static_cast<int>(i);
  }
  return inverse;
}

Shape PermutedShape(const Shape& shape, absl::Span<const int> permutation) {
  const int r = shape.rank();
  CTXRL_CHECK_EQ(static_cast<int>(permutation.size()), r) << "Permute of " << shape.ToString();
  std::array<bool, kMaxRank> seen{};
  std::vector<int64_t> dims;
  for (int p : permutation) {
    CTXRL_CHECK(p >= 0 && p < r && !seen[static_cast<size_t>(p)])
        << "Permute: not a permutation of " << r << " axes";
    seen[static_cast<size_t>(p)] = true;
    dims.push_back(shape.dim(p));
  }
  return Shape(dims);
}

template <typename T>
void PermuteInto(const BasicTensor<T>& x, absl::Span<const int> permutation,
                 const BasicTensor<T>& out) {
  const Shape out_shape = PermutedShape(x.shape(), permutation);
  CTXRL_CHECK(out.shape() == out_shape) << "Permute of " << x.ShapeString() << " into "
                                        << out.ShapeString() << ": expected "
                                        << out_shape.ToString();
  const int r = x.rank();
  std::array<int64_t, kMaxRank> in_strides{};
  int64_t stride = 1;
  for (int i = r - 1; i >= 0; --i) {
    in_strides[static_cast<size_t>(i)] = stride;
    stride *= x.shape().dim(i);
  }
  // pad to four loops; the input is read with the permuted strides
  std::array<int64_t, kMaxRank> d{1, 1, 1, 1}, st{0, 0, 0, 0};
  for (int i = 0; i < r; ++i) {
    d[static_cast<size_t>(kMaxRank - r + i)] = out_shape.dim(i);
    st[static_cast<size_t>(kMaxRank - r + i)] =
        in_strides[static_cast<size_t>(permutation[static_cast<size_t>(i)])];
  }
  T* o = out.data();
  const T* in = x.data();
  // the last axis kept in place (a time-major view of [batch, time, features]): whole rows
  const bool rows = st[3] == 1;
  for (int64_t i0 = 0; i0 < d[0]; ++i0) {
    for (int64_t i1 = 0; i1 < d[1]; ++i1) {
      for (int64_t i2 = 0; i2 < d[2]; ++i2) {
        const T* row = in + i0 * st[0] + i1 * st[1] + i2 * st[2];
        if (rows) {
          std::memcpy(o, row, static_cast<size_t>(d[3]) * sizeof(T));
          o += d[3];
          continue;
        }
        for (int64_t i3 = 0; i3 < d[3]; ++i3) *o++ = row[i3 * st[3]];
      }
    }
  }
}

template <typename T>
BasicTensor<T> Permute(const BasicTensor<T>& x, absl::Span<const int> permutation) {
  BasicTensor<T> out = BasicTensor<T>::Empty(PermutedShape(x.shape(), permutation));
  PermuteInto(x, permutation, out);
  return out;
}

#define CTXRL_INSTANTIATE(T)                                                                   \
  template BasicTensor<T> Concat<T>(absl::Span<const BasicTensor<T>>, int);                    \
  template BasicTensor<T> Slice<T>(const BasicTensor<T>&, int, int64_t, int64_t);              \
  template void SliceAdd<T>(const BasicTensor<T>&, int, int64_t, const BasicTensor<T>&);       \
  template void SliceInto<T>(const BasicTensor<T>&, int, int64_t, const BasicTensor<T>&, bool); \
  template void CopyIntoSlice<T>(const BasicTensor<T>&, int, int64_t, const BasicTensor<T>&);  \
  template BasicTensor<T> IndexSelect<T>(const BasicTensor<T>&, int, absl::Span<const int64_t>); \
  template void IndexAdd<T>(const BasicTensor<T>&, int, absl::Span<const int64_t>,             \
                            const BasicTensor<T>&);                                            \
  template BasicTensor<T> Permute<T>(const BasicTensor<T>&, absl::Span<const int>);            \
  template void PermuteInto<T>(const BasicTensor<T>&, absl::Span<const int>,                   \
                               const BasicTensor<T>&);
CTXRL_INSTANTIATE(float)
CTXRL_INSTANTIATE(double)
#undef CTXRL_INSTANTIATE

}  // namespace ctxrl::tensor
