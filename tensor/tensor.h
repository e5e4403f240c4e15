// File: tensor/tensor.h
//
// `BasicTensor<T>`: a dense, contiguous, row-major array of rank 0 to 4 over a shared,
// 64-byte-aligned buffer. Copies are shallow (they share the buffer, like a shared_ptr);
// `Clone()` copies the data. Views (`Reshape`, `Rows`) share the buffer too and are cheap.
//
// ctxrl computes in float32 (`Tensor`); `DTensor` (double) exists so that every gradient is
// checked against finite differences in double precision with the very same kernels.
//
//   Tensor x = Tensor::Zeros({240, 256});
//   Tensor first = x.Rows(0, 12);          // view of rows 0..11, [12, 256]
//   auto m = x.matrix();                   // Eigen::Map, [240, 256] row-major
#ifndef CTXRL_TENSOR_TENSOR_H_
#define CTXRL_TENSOR_TENSOR_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/types/span.h"
#include "tensor/shape.h"

namespace ctxrl::tensor {

template <typename T>
class BasicTensor {
 public:
  using Scalar = T;
  using ArrayMap = Eigen::Map<Eigen::Array<T, Eigen::Dynamic, 1>>;
  using MatrixMap =
      Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

  // An undefined tensor (no buffer); defined() is false.
  BasicTensor() = default;

  // Uninitialised values.
  static BasicTensor Empty(const Shape& shape);
  static BasicTensor Zeros(const Shape& shape);
  static BasicTensor Full(const Shape& shape, T value);
  static BasicTensor Scalar0(T value) { return Full(Shape(), value); }
  // REQUIRES: values.size() == shape.num_elements().
  static BasicTensor FromVector(const Shape& shape, absl::Span<const T> values);

  bool defined() const { return buffer_ != nullptr; }
  const Shape& shape() const { return shape_; }
  int rank() const { return shape_.rank(); }
  int64_t dim(int axis) const { return shape_.dim(shape_.NormalizeAxis(axis)); }
  int64_t size() const { return shape_.num_elements(); }
  std::string ShapeString() const { return shape_.ToString(); }

  // Shallow constness, as with a shared_ptr: a const tensor's data can be written. Code that
  // must not write takes `const T*` from data() of a const tensor by convention.
  T* data() const { return buffer_.get() + offset_; }
  // The single value. REQUIRES: size() == 1.
  T item() const;
  // Element at a flat (row-major) index. REQUIRES: 0 <= index < size().
  T& operator[](int64_t index) const;
  // Element (i, j) of a rank-2 tensor.
  T& at(int64_t i, int64_t j) const;

  // A view with another shape and the same elements. REQUIRES: same number of elements.
  BasicTensor Reshape(const Shape& shape) const;
  // A view of rows [start, start + count) along axis 0. REQUIRES: rank >= 1, in range.
  BasicTensor Rows(int64_t start, int64_t count) const;
  // A deep copy.
  BasicTensor Clone() const;
  // Copies `source`'s values into this tensor. REQUIRES: same shape.
  void CopyFrom(const BasicTensor& source) const;
  void Fill(T value) const;
  void SetZero() const { Fill(T(0)); }
  // True when both tensors view the same buffer (not necessarily the same elements).
  bool SharesBufferWith(const BasicTensor& other) const { return buffer_ == other.buffer_; }
  // How many tensors hold this buffer (this one and every copy or view of it); the compiled
  // graph's planner uses it to find buffers that something outside the graph still reads.
  long buffer_use_count() const { return buffer_.use_count(); }

  // The values in row-major order; empty for an undefined tensor.
  std::vector<T> ToVector() const;
  template <typename U>
  BasicTensor<U> Cast() const;
  // Shape and (up to `max_values`) values, for messages and debugging.
  std::string ToString(int max_values = 16) const;

  // Eigen views of the data: flat [size()] array, and a row-major matrix [rows, cols] where
  // cols is the last dimension (rank >= 1) and rows the product of the others.
  ArrayMap array() const { return ArrayMap(data(), size()); }
  MatrixMap matrix() const;

 private:
  BasicTensor(std::shared_ptr<T> buffer, int64_t offset, const Shape& shape)
      : buffer_(std::move(buffer)), offset_(offset), shape_(shape) {}

  std::shared_ptr<T> buffer_;
  int64_t offset_ = 0;
  Shape shape_;
};

using Tensor = BasicTensor<float>;
using DTensor = BasicTensor<double>;

extern template class BasicTensor<float>;
extern template class BasicTensor<double>;

}  // namespace ctxrl::tensor

#endif  // CTXRL_TENSOR_TENSOR_H_
