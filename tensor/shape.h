// File: tensor/shape.h
//
// The dimensions of a dense, row-major tensor of rank 0 to 4.
#ifndef CTXRL_TENSOR_SHAPE_H_
#define CTXRL_TENSOR_SHAPE_H_

#include <array>
#include <cstdint>
#include <initializer_list>
#include <string>

#include "absl/types/span.h"

namespace ctxrl::tensor {

inline constexpr int kMaxRank = 4;

class Shape {
 public:
  // Rank 0: a scalar with one element.
  Shape() = default;
  // REQUIRES: at most kMaxRank dimensions, each >= 0.
  Shape(std::initializer_list<int64_t> dims);
  explicit Shape(absl::Span<const int64_t> dims);

  int rank() const { return rank_; }
  // REQUIRES: 0 <= axis < rank().
  int64_t dim(int axis) const;
  int64_t operator[](int axis) const { return dim(axis); }
  absl::Span<const int64_t> dims() const { return absl::MakeConstSpan(dims_.data(), rank_); }
  int64_t num_elements() const;

  // Maps a possibly negative axis (-1 = last) into [0, rank()). CHECK-fails outside.
  int NormalizeAxis(int axis) const;
  // This shape with `axis` replaced by `size` (or removed when size < 0).
  Shape WithDim(int axis, int64_t size) const;

  bool operator==(const Shape& other) const;
  bool operator!=(const Shape& other) const { return !(*this == other); }

  // "[240, 256]"
  std::string ToString() const;

 private:
  int rank_ = 0;
  std::array<int64_t, kMaxRank> dims_{};
};

// NumPy broadcasting of two shapes: dimensions are aligned from the right and must be equal
// or 1. Sets `ok` to false (and returns an empty shape) when they are incompatible.
Shape BroadcastShapes(const Shape& a, const Shape& b, bool* ok);

}  // namespace ctxrl::tensor

#endif  // CTXRL_TENSOR_SHAPE_H_
