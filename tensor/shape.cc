#include "tensor/shape.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/check.h"

namespace ctxrl::tensor {

Shape::Shape(std::initializer_list<int64_t> dims)
    : Shape(absl::MakeConstSpan(dims.begin(), dims.size())) {}

Shape::Shape(absl::Span<const int64_t> dims) : rank_(static_cast<int>(dims.size())) {
  CTXRL_CHECK_LE(rank_, kMaxRank) << "tensor rank";
  for (int i = 0; i < rank_; ++i) {
    CTXRL_CHECK_GE(dims[static_cast<size_t>(i)], 0) << "negative dimension";
    dims_[static_cast<size_t>(i)] = dims[static_cast<size_t>(i)];
  }
}

int64_t Shape::dim(int axis) const {
  CTXRL_CHECK(axis >= 0 && axis < rank_) << "axis " << axis << " of shape " << ToString();
  return dims_[static_cast<size_t>(axis)];
}

int64_t Shape::num_elements() const {
  int64_t n = 1;
  for (int i = 0; i < rank_; ++i) n *= dims_[static_cast<size_t>(i)];
  return n;
}

int Shape::NormalizeAxis(int axis) const {
  const int normalized = axis < 0 ? axis + rank_ : axis;
  CTXRL_CHECK(normalized >= 0 && normalized < rank_)
      << "axis " << axis << " out of range for shape " << ToString();
  return normalized;
}

Shape Shape::WithDim(int axis, int64_t size) const {
  const int a = NormalizeAxis(axis);
  std::array<int64_t, kMaxRank> dims{};
  int rank = 0;
  for (int i = 0; i < rank_; ++i) {
    if (i != a) {
      dims[static_cast<size_t>(rank++)] = dims_[static_cast<size_t>(i)];
    } else if (size >= 0) {
      dims[static_cast<size_t>(rank++)] = size;
    }
  }
  return Shape(absl::MakeConstSpan(dims.data(), static_cast<size_t>(rank)));
}

bool Shape::operator==(const Shape& other) const {
  return rank_ == other.rank_ &&
         std::equal(dims_.begin(), dims_.begin() + rank_, other.dims_.begin());
}

std::string Shape::ToString() const { return absl::StrCat("[", absl::StrJoin(dims(), ", "), "]"); }

Shape BroadcastShapes(const Shape& a, const Shape& b, bool* ok) {
  const int rank = std::max(a.rank(), b.rank());
  std::array<int64_t, kMaxRank> dims{};
  *ok = true;
  for (int i = 0; i < rank; ++i) {
    const int ia = a.rank() - rank + i, ib = b.rank() - rank + i;
    const int64_t da = ia >= 0 ? a.dim(ia) : 1, db = ib >= 0 ? b.dim(ib) : 1;
    if (da != db && da != 1 && db != 1) {
      *ok = false;
      return Shape();
    }
    dims[static_cast<size_t>(i)] = da == 1 ? db : da;
  }
  return Shape(absl::MakeConstSpan(dims.data(), static_cast<size_t>(rank)));
}

}  // namespace ctxrl::tensor
