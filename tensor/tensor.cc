#include "tensor/tensor.h"

#include <algorithm>
#include <cstring>

#include "absl/strings/str_cat.h"
#include "base/check.h"
#include "tensor/allocator.h"

namespace ctxrl::tensor {

template <typename T>
BasicTensor<T> BasicTensor<T>::Empty(const Shape& shape) {
  const size_t bytes = static_cast<size_t>(shape.num_elements()) * sizeof(T);
  T* raw = static_cast<T*>(AllocateBuffer(bytes));
  return BasicTensor(std::shared_ptr<T>(raw, [bytes](T* p) { FreeBuffer(p, bytes); }), 0, shape);
}

template <typename T>
BasicTensor<T> BasicTensor<T>::Zeros(const Shape& shape) {
  BasicTensor t = Empty(shape);
  t.SetZero();
  return t;
}

template <typename T>
BasicTensor<T> BasicTensor<T>::Full(const Shape& shape, T value) {
  BasicTensor t = Empty(shape);
  t.Fill(value);
  return t;
}

template <typename T>
BasicTensor<T> BasicTensor<T>::FromVector(const Shape& shape, absl::Span<const T> values) {
  CTXRL_CHECK_EQ(static_cast<int64_t>(values.size()), shape.num_elements())
      << "FromVector: " << values.size() << " values for shape " << shape.ToString();
  BasicTensor t = Empty(shape);
  std::copy(values.begin(), values.end(), t.data());
  return t;
}

template <typename T>
T BasicTensor<T>::item() const {
  CTXRL_CHECK_EQ(size(), 1) << "item() of a tensor of shape " << ShapeString();
  return data()[0];
}

template <typename T>
T& BasicTensor<T>::operator[](int64_t index) const {
  CTXRL_CHECK(index >= 0 && index < size()) << "index " << index << " of shape " << ShapeString();
  return data()[index];
}

template <typename T>
T& BasicTensor<T>::at(int64_t i, int64_t j) const {
  CTXRL_CHECK_EQ(rank(), 2) << "at(i, j) of shape " << ShapeString();
  CTXRL_CHECK(i >= 0 && i < shape_.dim(0) && j >= 0 && j < shape_.dim(1))
      << "index (" << i << ", " << j << ") of shape " << ShapeString();
  return data()[i * shape_.dim(1) + j];
}

template <typename T>
BasicTensor<T> BasicTensor<T>::Reshape(const Shape& shape) const {
  CTXRL_CHECK_EQ(shape.num_elements(), size())
      << "Reshape " << ShapeString() << " to " << shape.ToString();
  return BasicTensor(buffer_, offset_, shape);
}

template <typename T>
BasicTensor<T> BasicTensor<T>::Rows(int64_t start, int64_t count) const {
  CTXRL_CHECK_GE(rank(), 1) << "Rows of a scalar";
  CTXRL_CHECK(start >= 0 && count >= 0 && start + count <= shape_.dim(0))
      << "Rows(" << start << ", " << count << ") of shape " << ShapeString();
  const int64_t row_size = shape_.dim(0) == 0 ? 0 : size() / shape_.dim(0);
  return BasicTensor(buffer_, offset_ + start * row_size, shape_.WithDim(0, count));
}

template <typename T>
BasicTensor<T> BasicTensor<T>::Clone() const {
  BasicTensor t = Empty(shape_);
  t.CopyFrom(*this);
  return t;
}

template <typename T>
void BasicTensor<T>::CopyFrom(const BasicTensor& source) const {
  CTXRL_CHECK(source.shape() == shape_)
      << "CopyFrom " << source.ShapeString() << " into " << ShapeString();
  if (size() > 0 && data() != source.data()) {
    std::memmove(data(), source.data(), static_cast<size_t>(size()) * sizeof(T));
  }
}

template <typename T>
void BasicTensor<T>::Fill(T value) const {
  std::fill(data(), data() + size(), value);
}

template <typename T>
std::vector<T> BasicTensor<T>::ToVector() const {
  if (!defined()) return {};
  return std::vector<T>(data(), data() + size());
}

template <typename T>
template <typename U>
BasicTensor<U> BasicTensor<T>::Cast() const {
  BasicTensor<U> out = BasicTensor<U>::Empty(shape_);
  for (int64_t i = 0; i < size(); ++i) out.data()[i] = static_cast<U>(data()[i]);
  return out;
}

template <typename T>
std::string BasicTensor<T>::ToString(int max_values) const {
  std::string s = absl::StrCat("tensor", ShapeString(), " {");
  const int64_t n = std::min<int64_t>(size(), max_values);
  for (int64_t i = 0; i < n; ++i) absl::StrAppend(&s, i ? ", " : "", data()[i]);
  if (n < size()) absl::StrAppend(&s, ", ...");
  return s + "}";
}

template <typename T>
typename BasicTensor<T>::MatrixMap BasicTensor<T>::matrix() const {
  CTXRL_CHECK_GE(rank(), 1) << "matrix() of a scalar";
  const int64_t cols = shape_.dim(rank() - 1);
  const int64_t rows = cols == 0 ? 0 : size() / cols;
  return MatrixMap(data(), rows, cols);
}

template class BasicTensor<float>;
template class BasicTensor<double>;
template BasicTensor<double> BasicTensor<float>::Cast<double>() const;
template BasicTensor<float> BasicTensor<double>::Cast<float>() const;
template BasicTensor<float> BasicTensor<float>::Cast<float>() const;
template BasicTensor<double> BasicTensor<double>::Cast<double>() const;

}  // namespace ctxrl::tensor
